robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
adapter:
  type: rmp/damping
  params: {eta: 1.0}
