robot:
  urdf: ../../robots/panda/panda.urdf
world:
  obstacles:
    - name: ball
      type: sphere
      radius: 0.05
      motion: {type: circular, radius: 0.1}
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
