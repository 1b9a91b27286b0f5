robot:
  urdf: ../../robots/panda/panda.urdf
world:
  obstacles:
    - {name: ball, type: sphere, radius: 0.05, position: [0.5, 0, 0.5]}
tree:
  collision:
    type: map/collision
    params: {allowed: [panda_link2 panda_link4, panda_link3 panda_lnk5]}
    children:
      avoid: {type: rmp/collision_avoidance}
simulation:
  duration: 1.0
