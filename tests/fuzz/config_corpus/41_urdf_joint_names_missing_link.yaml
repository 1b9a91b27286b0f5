robot:
  urdf: urdf/missing_link.urdf
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
