robot:
  urdf: ../../robots/panda/panda.urdf
  q0: [0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796]
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
