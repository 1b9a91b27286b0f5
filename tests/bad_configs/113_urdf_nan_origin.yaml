robot:
  urdf: urdf/nan_origin.urdf
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
