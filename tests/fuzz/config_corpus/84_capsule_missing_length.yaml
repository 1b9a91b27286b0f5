robot:
  urdf: ../../robots/panda/panda.urdf
world:
  obstacles:
    - name: pole
      type: capsule
      position: [0.4, -0.3, 0.5]
      radius: 0.03
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
