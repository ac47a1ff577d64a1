landmarks:
  door:
    keyframe: 0
