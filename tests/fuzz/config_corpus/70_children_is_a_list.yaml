robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  joints:
    type: map/joint_subset
    children:
      - type: rmp/damping
simulation:
  duration: 1.0
