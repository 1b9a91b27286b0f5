robot:
  urdf: ../../robots/panda/panda.urdf
  collision_bodies:
    panda_link7: {type: sphere, radius: 0.05}
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
