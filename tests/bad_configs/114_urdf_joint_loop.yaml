robot:
  urdf: urdf/joint_loop.urdf
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
