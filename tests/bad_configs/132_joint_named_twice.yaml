# A joint named twice in a joint subset would count twice in every metric below it.
robot:
  urdf: ../../robots/planar_3link/planar_3link.urdf
tree:
  wrist:
    type: map/joint_subset
    params: {joints: [joint2, joint3, joint2]}
    children:
      calm: {type: rmp/damping}
simulation: {duration: 0.1}
