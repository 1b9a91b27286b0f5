robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  hand:
    type: map/link_point
    params:
      link: panda_hand_tcp
      offset: [0.0, 0.0, 0.05, 1.0]
    children:
      calm:
        type: rmp/damping
simulation:
  duration: 1.0
