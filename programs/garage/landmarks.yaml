# Landmarks of the generated garage world (seed 1). Each bbox [x, y, w, h]
# frames, in keyframes/<keyframe>/cam<camera>.jpg, every pixel the renderer drew for
# that object; the landmark's roadmap node is its keyframe.
landmarks:
  ramp:
    label: ramp up
    keyframe: 96
    camera: 0
    bbox: [0, 339, 960, 261]
  pillar:
    label: painted pillar
    keyframe: 175
    camera: 1
    bbox: [580, 0, 114, 472]
  sign:
    label: level sign
    keyframe: 130
    camera: 0
    bbox: [404, 149, 152, 92]
  object:
    label: crate
    keyframe: 106
    camera: 5
    bbox: [304, 337, 244, 263]
