# navlang path of ../programs/tour.nav (world ../world/world.toml), metres
# poses in the `map` frame; the RViz Nav2 panel reads every pose in `map`
waypoints:
  waypoint0:
    pose: [0.0, 0.0, 0.0]
    orientation: [1.0, 0.0, 0.0, 0.0]
  waypoint1:
    pose: [0.333333, 0.0, 0.0]
    orientation: [0.983954, 0.0, 0.0, 0.178425]
  waypoint2:
    pose: [1.0, 0.25, 0.0]
    orientation: [0.707107, 0.0, 0.0, 0.707107]
  waypoint3:
    pose: [1.0, 1.5, 0.1]
    orientation: [0.707107, 0.0, 0.0, -0.707107]
  waypoint4:
    pose: [1.0, 0.25, 0.0]
    orientation: [1.0, 0.0, 0.0, 0.0]
  waypoint5:
    pose: [2.0, 0.25, 0.0]
    orientation: [0.0, 0.0, 0.0, 1.0]
  waypoint6:
    pose: [1.0, 0.25, 0.0]
    orientation: [1.0, 0.0, 0.0, 0.0]
  waypoint7:
    pose: [2.0, 0.25, 0.0]
    orientation: [0.0, 0.0, 0.0, 1.0]
  waypoint8:
    pose: [1.0, 0.25, 0.0]
    orientation: [0.707107, 0.0, 0.0, 0.707107]
  waypoint9:
    pose: [1.0, 1.5, 0.1]
    orientation: [0.229753, 0.0, 0.0, 0.973249]
  waypoint10:
    pose: [0.0, 2.0, 0.0]
    orientation: [0.229753, 0.0, 0.0, 0.973249]
