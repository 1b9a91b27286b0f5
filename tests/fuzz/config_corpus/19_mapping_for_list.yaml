robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  arm:
    type: map/joint_subset
    params:
      joints: {first: panda_joint1, second: panda_joint2}
    children:
      calm:
        type: rmp/damping
simulation:
  duration: 1.0
