landmarks:
  door:
    keyframe: zero
  pillar:
    keyframe: 2
    bbox: [1, 2, 3]
  sign:
    node: 1
    label: 7
  exit: 4
