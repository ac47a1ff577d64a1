# Six synchronised pinhole cameras in a ring, 60 degrees apart; camera i is turned
# 60*i degrees clockwise (seen from above) from camera 0, which looks ahead.
# R, t take camera-0 coordinates (x right, y down, z forward) into camera i's.
cameras:
  - name: cam0
    width: 960
    height: 600
    K: [520.0, 520.0, 479.5, 299.5]
    R: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    t: [0.0, 0.0, 0.0]
  - name: cam1
    width: 960
    height: 600
    K: [520.0, 520.0, 479.5, 299.5]
    R: [[0.5, 0.0, -0.866025403784], [0.0, 1.0, 0.0], [0.866025403784, 0.0, 0.5]]
    t: [0.0, 0.0, 0.0]
  - name: cam2
    width: 960
    height: 600
    K: [520.0, 520.0, 479.5, 299.5]
    R: [[-0.5, 0.0, -0.866025403784], [0.0, 1.0, 0.0], [0.866025403784, 0.0, -0.5]]
    t: [0.0, 0.0, 0.0]
  - name: cam3
    width: 960
    height: 600
    K: [520.0, 520.0, 479.5, 299.5]
    R: [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]
    t: [0.0, 0.0, 0.0]
  - name: cam4
    width: 960
    height: 600
    K: [520.0, 520.0, 479.5, 299.5]
    R: [[-0.5, 0.0, 0.866025403784], [0.0, 1.0, 0.0], [-0.866025403784, 0.0, -0.5]]
    t: [0.0, 0.0, 0.0]
  - name: cam5
    width: 960
    height: 600
    K: [520.0, 520.0, 479.5, 299.5]
    R: [[0.5, 0.0, 0.866025403784], [0.0, 1.0, 0.0], [-0.866025403784, 0.0, 0.5]]
    t: [0.0, 0.0, 0.0]
