robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  calm:
    type: rmp/damping
   params: {eta: 1.0}
simulation:
  duration: 1.0
