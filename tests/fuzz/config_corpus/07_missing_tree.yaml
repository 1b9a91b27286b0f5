robot:
  urdf: ../../robots/panda/panda.urdf
simulation:
  duration: 1.0
