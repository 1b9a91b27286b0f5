robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  calm:
    type: rmp/damping
    params: {eta: 2.0}
    wieght: 0.5
simulation:
  duration: 1.0
