robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  calm:
    type: rmp/damping
simulation:
  duration: .inf
