# A value reached through a YAML alias: the error is at the alias, with a note naming where the value is written.
robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  hand:
    type: map/link_point
    params: {link: panda_hand_tcp}
    children:
      reach: {type: rmp/spring_damper, params: &gains {goal: [0.45, 0.25, 0.35], k_p: -25, k_d: 10, metric: 10}}
      reach2: {type: rmp/spring_damper, params: *gains}
simulation: {duration: 0.1}
