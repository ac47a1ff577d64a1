landmarks:
  door:
    keyframe: 0
  pillar:
    keyframe: 2
  door:   # the back door
    keyframe: 1
