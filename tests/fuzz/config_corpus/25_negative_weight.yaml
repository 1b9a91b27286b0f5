robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  calm:
    type: rmp/damping
    weight: -0.5
simulation:
  duration: 1.0
