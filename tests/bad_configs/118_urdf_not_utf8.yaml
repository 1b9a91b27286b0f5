robot:
  urdf: urdf/not_utf8.urdf
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
