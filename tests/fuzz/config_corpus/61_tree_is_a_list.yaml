robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  - type: rmp/damping
    params: {eta: 2.0}
simulation:
  duration: 1.0
