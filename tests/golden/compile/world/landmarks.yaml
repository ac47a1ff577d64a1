# A corridor from door to exit, crossed at corner by a corridor from north to south; the
# island is a separate part of the roadmap.
landmarks:
  door:
    node: 100
  corner:
    node: 105
  exit:
    node: 110
  north:
    node: 115
  south:
    node: 120
  island:
    node: 121
