robot:
  urdf: ../../robots/panda/panda.urdf
  q0: [0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398]
tree:
  hand:
    type: map/link_point
    params: {link: panda_hand_tcp}
    children:
      reach:
        type: rmp/spring_damper
        params: {goal: [0.45, 0.25, 0.35], k_p: 25, k_d: 10, metric: 10}
  joints:
    type: map/joint_subset
    children:
      damping:
        type: rmp/damping
        params: {eta: 2.0, metric: 0.05}
simulation:
  duration: 3.0
  dt: 0.001
