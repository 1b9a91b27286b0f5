robot:
  urdf: ../../robots/panda/panda.urdf
world:
  obstacles:
    - {name: rod, radius: 0.02}
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
