robot:
  urdf: ../../robots/panda/panda.urdf
  base_positon: [0.0, 0.0, 0.1]
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
