robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 2.0
  dt: 0.001
  max_faults: -2
  stop_speed: -0.1
  regularization: -1
  max_condition: 1
  condition_estimate: exakt
