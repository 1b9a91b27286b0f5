robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  collision:
    type: map/collision
    children:
      avoid:
        type: rmp/collision_avoidance
        params: {r: 0.05, x_min: 0.08}
simulation:
  duration: 1.0
