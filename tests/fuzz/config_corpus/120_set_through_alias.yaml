# --set on a value a YAML alias shares with its anchor would change both places: an error, not a silent change.
robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  hand:
    type: map/link_point
    params: {link: panda_hand_tcp}
    children:
      reach: {type: rmp/spring_damper, params: &gains {goal: [0.45, 0.25, 0.35], k_p: 25, k_d: 10, metric: 10}}
      reach2: {type: rmp/spring_damper, params: *gains}
simulation: {duration: 0.1}
