landmarks:
  door:
    keyframe: 0
    label: front
    keyframe: 1
