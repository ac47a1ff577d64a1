image: map.png
negate: 0
