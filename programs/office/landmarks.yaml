# Landmarks of the generated office world (seed 1). Each bbox [x, y, w, h]
# frames, in keyframes/<keyframe>/cam<camera>.jpg, every pixel the renderer drew for
# that object; the landmark's roadmap node is its keyframe.
landmarks:
  door:
    label: office door
    keyframe: 37
    camera: 1
    bbox: [188, 0, 229, 600]
  pillar:
    label: pillar
    keyframe: 5
    camera: 5
    bbox: [505, 0, 276, 600]
  sign:
    label: fire safety sign
    keyframe: 12
    camera: 5
    bbox: [489, 20, 246, 214]
  exit:
    label: exit door
    keyframe: 17
    camera: 5
    bbox: [543, 0, 229, 600]
  corner:
    label: corner cabinet
    keyframe: 22
    camera: 5
    bbox: [449, 0, 374, 600]
