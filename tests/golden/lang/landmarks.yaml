# landmarks for the name-resolution golden cases
landmarks:
  door:
    keyframe: 0
  pillar:
    keyframe: 3
  exit:
    keyframe: 7
  sign:
    keyframe: 9
  loading bay:
    keyframe: 12
  "café":
    keyframe: 14
