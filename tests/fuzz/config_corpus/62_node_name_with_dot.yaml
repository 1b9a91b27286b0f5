robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  joints:
    type: map/joint_subset
    children:
      calm.v2:
        type: rmp/damping
simulation:
  duration: 1.0
