robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  hand:
    type: map/link_point
    params: {link: panda_hand_tcp}
    children:
      reach:
        type: rmp/spring_damper
        params: {goal: [0.45, .inf, 0.35]}
simulation:
  duration: 1.0
