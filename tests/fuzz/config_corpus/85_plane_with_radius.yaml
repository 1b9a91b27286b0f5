robot:
  urdf: ../../robots/panda/panda.urdf
world:
  obstacles:
    - name: floor
      type: plane
      position: [0.0, 0.0, -0.01]
      radius: 2.0
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
