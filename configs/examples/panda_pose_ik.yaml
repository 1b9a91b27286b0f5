# panda_pose.yaml with global guidance: rmp/posture takes its goal from inverse kinematics of the hand's pose goal
# (ik_link), so the reactive tree is pulled out of the local minima of a purely reactive policy (another IK branch,
# the elbow held at its limit) that keep panda_pose.yaml from 4 of 100 random poses.
#   build/bin/rmpkit run configs/examples/panda_pose_ik.yaml
# The closed-loop test (tests/test_closed_loop.cpp) runs this file for the same 100 seeded random poses and starts as
# panda_pose.yaml, overriding also tree.guide.params.ik_position and ik_orientation_rpy. The goal is written once
# (the YAML anchors &position and &rpy) and read by the targets and by the guide.
robot:
  urdf: ../../robots/panda/panda.urdf
  q0: [0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398]

tree:
  hand:
    type: map/link_point
    params: {link: panda_hand_tcp}
    children:
      reach:
        type: rmp/position_target
        params: {goal: &position [0.45, 0.2, 0.35], k_p: 20, k_d: 12, m: 10, tolerance: 0.001}
  wrist:
    type: map/frame_orientation
    params: {link: panda_hand_tcp, goal_rpy: &rpy [3.0, 0.3, 0.5]}
    children:
      align:
        type: rmp/orientation_target
        params: {k_p: 20, k_d: 12, m: 10, tolerance: 0.01}
  # The joint-space goal: the IK solution of the same pose nearest `goal` (the ready posture), solved when the tree
  # is built. Its metric is small against the targets' (10): it guides the redundancy, the targets do the reaching.
  guide:
    type: rmp/posture
    params:
      goal: [0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398]
      ik_link: panda_hand_tcp
      ik_position: *position
      ik_orientation_rpy: *rpy
      ik_margin: 0.2
      k_p: 4
      k_d: 4
      metric: 1.0
  joints:
    type: map/joint_subset
    children:
      damping:
        type: rmp/damping
        params: {eta: 2.0, metric: 0.01}
  limits:
    type: rmp/joint_limits
    params: {metric: 0.1, zone: 0.2, barrier_metric: 1.0, barrier: 1.0}

simulation:
  duration: 10.0
  dt: 0.002
  stop_speed: 1.0e-3
  stop_hold: 0.5

outputs:
  log_every: 10
