robot:
  urdf: ../../robots/planar_3link/planar_3link.urdf
tree:
  joints:
    type: map/joint_subset
    children:
      posture:
        type: rmp/spring_damper
        params:
          goal: [0.0, 0.5, -0.5]
          k_p: 0
          k_d: 2
simulation:
  duration: 1.0
