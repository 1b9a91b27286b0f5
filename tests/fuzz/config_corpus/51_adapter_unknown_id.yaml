robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  calm:
    type: rmp/damping
    mission: true
adapter:
  type: adapter/rl_weights
  params: {rate: 10}
simulation:
  duration: 1.0
