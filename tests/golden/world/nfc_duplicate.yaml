# the same name twice: precomposed, then e + U+0301
landmarks:
  café:
    node: 0
  café:
    node: 1
