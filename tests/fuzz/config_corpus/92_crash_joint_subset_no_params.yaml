robot:
  urdf: ../../robots/free_flyer/inspection_drone.urdf
tree:
  joints:
    type: map/joint_subset
    children:
      calm:
        type: rmp/damping
simulation:
  duration: 1.0
