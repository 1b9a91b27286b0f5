robot:
  urdf: urdf/malformed.urdf
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
