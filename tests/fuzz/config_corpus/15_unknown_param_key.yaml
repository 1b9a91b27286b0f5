robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  joints:
    type: map/joint_subset
    children:
      calm:
        type: rmp/damping
        params: {eta: 2.0, metrc: 0.05}
simulation:
  duration: 1.0
