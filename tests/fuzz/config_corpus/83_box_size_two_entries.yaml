robot:
  urdf: ../../robots/panda/panda.urdf
world:
  obstacles:
    - name: table
      type: box
      position: [0.6, 0.0, -0.05]
      size: [1.2, 0.8]
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
