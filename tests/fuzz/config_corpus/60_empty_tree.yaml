robot:
  urdf: ../../robots/panda/panda.urdf
tree: {}
simulation:
  duration: 1.0
