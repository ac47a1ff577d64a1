landmarks:
  door:
    kyframe: 0
  pillar:
    keyframe: 2
    lable: the pillar
