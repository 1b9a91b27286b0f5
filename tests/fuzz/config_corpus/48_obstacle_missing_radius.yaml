robot:
  urdf: ../../robots/panda/panda.urdf
world:
  obstacles:
    - name: ball
      type: sphere
      position: [0.5, 0.0, 0.4]
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
