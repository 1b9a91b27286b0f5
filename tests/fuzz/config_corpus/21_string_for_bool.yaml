robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  calm:
    type: rmp/damping
    enabled: sometimes
simulation:
  duration: 1.0
