robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  joints:
    type: map/joint_subset
    children:
      calm:
        type: rmp/damping
        params: {eta: 1.0}
      calm:
        type: rmp/damping
        params: {eta: 3.0}
simulation:
  duration: 1.0
