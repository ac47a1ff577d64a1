image: map.png
resolution: 0.05
origin: [-1.0, -1.0, 0.0
negate: 0
