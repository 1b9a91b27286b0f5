robot:
  urdf: urdf/bad_limit.urdf
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
