robot:
  urdf: ../../robots/free_flyer/inspection_drone.urdf
tree:
  body:
    type: map/joint_subset
    params: {joints: [base_free]}
    children:
      calm:
        type: rmp/damping
simulation:
  duration: 1.0
