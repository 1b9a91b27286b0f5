robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  hand:
    type: map/link_point
    params: {offset: [0.0, 0.0, 0.1]}
    children:
      calm:
        type: rmp/damping
simulation:
  duration: 1.0
