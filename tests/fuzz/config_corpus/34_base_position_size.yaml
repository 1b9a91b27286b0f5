robot:
  urdf: ../../robots/panda/panda.urdf
  base_position: [0.2, 0.0]
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
