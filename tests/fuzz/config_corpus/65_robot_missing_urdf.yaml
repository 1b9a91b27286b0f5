robot:
  base_position: [0.0, 0.0, 0.5]
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
