robot:
  urdf: ../../robots/panda/panda.urdf
world:
  obstacles:
    - name: ball
      type: sphere
      radius: 0.05
      motion: {type: liner, amplitude: [0, 0.2, 0], period: 2}
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
