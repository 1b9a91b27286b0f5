robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  collision:
    type: map/collision
    params: {self_collision: false}
    children:
      avoid: {type: rmp/collision_avoidance}
simulation:
  duration: 1.0
