robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  calm:
  hold:
    type: rmp/damping
simulation:
  duration: 1.0
