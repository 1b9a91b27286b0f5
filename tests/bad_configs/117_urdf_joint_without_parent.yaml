robot:
  urdf: urdf/joint_without_parent.urdf
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
