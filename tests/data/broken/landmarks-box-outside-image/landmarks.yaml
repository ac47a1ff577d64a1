landmarks:
  door:
    keyframe: 0
    camera: 0
    bbox: [600, 100, 80, 40]
  pillar:
    keyframe: 2
    camera: 3
