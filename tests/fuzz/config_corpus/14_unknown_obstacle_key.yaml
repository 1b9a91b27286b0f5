robot:
  urdf: ../../robots/panda/panda.urdf
world:
  obstacles:
    - name: table
      type: box
      position: [0.5, 0.0, -0.05]
      size: [1.0, 1.0, 0.1]
      rotation: [0.0, 0.0, 0.3]
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
