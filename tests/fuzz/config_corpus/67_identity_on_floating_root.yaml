robot:
  urdf: ../../robots/free_flyer/inspection_drone.urdf
tree:
  same:
    type: map/identity
    children:
      calm:
        type: rmp/damping
simulation:
  duration: 1.0
