robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 0.05
  dt: 0.1
