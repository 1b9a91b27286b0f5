robot:
  urdf: ../../robots/planar_3link/planar_3link.urdf
tree:
  wrist:
    type: map/joint_subset
    params:
      joints: [joint2, joint_3]
    children:
      calm:
        type: rmp/damping
simulation:
  duration: 1.0
