robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  hand:
    type: map/link_point
    children:
      calm:
        type: rmp/damping
simulation:
  duration: 1.0
