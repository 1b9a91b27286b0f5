robot:
  urdf: ../../robots/panda/panda.urdf
  base_position: true
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
