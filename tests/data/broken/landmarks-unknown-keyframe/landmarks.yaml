landmarks:
  door:
    keyframe: 0
  pillar:
    keyframe: 12
  sign:
    node: 40
