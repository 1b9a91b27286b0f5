robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  collision:
    type: map/collision
    params: {allowed: [panda_link2]}
    children:
      avoid: {type: rmp/collision_avoidance}
simulation:
  duration: 1.0
