robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  hand:
    type: map/link_point
    params: {link: panda_hand_tcp}
    children:
      collision:
        type: map/collision
simulation:
  duration: 1.0
