# landmarks
landmarks:
  door:
    keyframe: 0
  pillar:
    keyframe: 2
    label: the pillar
