robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  calm:
    type: rmp/damping
    params: [2.0, 0.05]
simulation:
  duration: 1.0
