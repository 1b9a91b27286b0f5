robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  calm:
    type: rmp/damping
    params: {eta: .nan}
simulation:
  duration: 1.0
