robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  calm: rmp/damping
simulation:
  duration: 1.0
