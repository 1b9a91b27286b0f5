# The Panda's hand reaches a point past a box in its way that it must not enter (rmp/keep_out_box, built out of tree):
#   RMPKIT_PLUGIN_PATH=build/lib/rmpkit/plugins rmpkit run keep_out_box.yaml
# The URDF path is relative to this file (the repository's robots/); an installed rmpkit has the same robots in
# <prefix>/share/rmpkit/robots (--set robot.urdf=<prefix>/share/rmpkit/robots/panda/panda.urdf).
robot:
  urdf: ../../../robots/panda/panda.urdf
  q0: [0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398]

tree:
  hand:
    type: map/link_point
    params: {link: panda_hand_tcp}
    children:
      reach:
        type: rmp/position_target
        params: {goal: [0.45, 0.25, 0.35], k_p: 20, k_d: 10, metric: directional, m_max: 10, m_min: 10}
      keep_out:
        type: rmp/keep_out_box
        params: {center: [0.38, 0.13, 0.46], size: [0.12, 0.12, 0.12], radius: 0.08, k_p: 40, k_d: 10, metric: 20}
  joints:
    type: map/joint_subset
    children:
      damping:
        type: rmp/damping
        params: {eta: 2.0, metric: 0.05}
      posture:
        type: rmp/spring_damper
        params: {goal: [0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398], k_p: 2, k_d: 3, metric: 0.005}

simulation:
  duration: 3.0
  dt: 0.001

outputs:
  log_every: 10
