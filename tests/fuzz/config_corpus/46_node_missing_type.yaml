robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  calm:
    params: {eta: 2.0, metric: 0.05}
simulation:
  duration: 1.0
