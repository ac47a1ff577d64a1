cameras:
  - name: front
    width: 640
    height: 480
    K: [500, 500, 319.5, 239.5]
    R: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    t: [0, 0, 0]
