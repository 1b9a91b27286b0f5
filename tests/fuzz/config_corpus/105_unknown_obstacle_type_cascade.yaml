robot:
  urdf: ../../robots/panda/panda.urdf
world:
  obstacles:
    - {name: ball, type: sphere, position: [0.5, 0.0, 0.4], radius: 0.05}
    - {name: post, type: cylnder, position: [0.3, 0.3, 0.0], radius: 0.04, length: 0.8}
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
