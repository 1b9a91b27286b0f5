robot:
  urdf: urdf/no_limits.urdf
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
