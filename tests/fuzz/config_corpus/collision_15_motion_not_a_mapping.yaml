robot:
  urdf: ../../robots/panda/panda.urdf
world:
  obstacles:
    - {name: ball, type: sphere, radius: 0.05, motion: linear}
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
