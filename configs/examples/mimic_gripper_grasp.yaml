# The mimic gripper (robots/mimic_gripper: the right finger is a URDF <mimic> joint of the left one) reaches a
# point with its tcp while a posture opens the left finger towards 0.05 m, past what the right finger allows
# (0.035 m): rmp/joint_limits guards the left finger's narrowed box [0, 0.035] m, so both fingers stay inside theirs.
#   build/bin/rmpkit run configs/examples/mimic_gripper_grasp.yaml
robot:
  urdf: ../../robots/mimic_gripper/mimic_gripper.urdf
  q0: [0.0, 0.3, 0.6, 0.0, 0.01]

tree:
  tcp:
    type: map/link_point
    params: {link: tcp}
    children:
      reach:
        type: rmp/position_target
        params: {goal: [0.4, 0.2, 0.35], k_p: 10, k_d: 8, m: 10}
  open:
    type: rmp/posture
    params: {joints: [left_finger_joint], goal: [0.05], k_p: 20, k_d: 8, metric: 1.0}
  joints:
    type: map/joint_subset
    children:
      damping:
        type: rmp/damping
        params: {eta: 4.0, metric: 0.1}
  limits:
    type: rmp/joint_limits
    params: {joints: [joint1, joint2, joint3, joint4]}
  finger_limits:                       # the finger's range is 0.035 m: a barrier band of 5 mm, not the default 0.2
    type: rmp/joint_limits
    params: {joints: [left_finger_joint], zone: 0.005}

simulation:
  duration: 4.0
  dt: 0.002

outputs:
  log_every: 10
