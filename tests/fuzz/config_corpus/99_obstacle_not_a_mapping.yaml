robot:
  urdf: ../../robots/panda/panda.urdf
world:
  obstacles:
    - ball
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
