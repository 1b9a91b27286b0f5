# The configuration of the random-world campaign (rmpkit_campaign random-worlds, docs/testing.md#campaigns): the
# tree of configs/examples/panda_obstacles.yaml (reach, collision avoidance, joint limits, posture, IK guidance,
# damping) with rmp/velocity_limits added, the Panda's URDF collision bodies, and a world that each run replaces.
# Per run the campaign sets robot.q0 (a random start), world.obstacles (random obstacles near the hand's path),
# tree.hand.reach.params.goal and tree.guide.params.ik_position (a random reachable target) by overrides.
#   build/bin/rmpkit run tests/campaigns/panda_random_world.yaml    # the placeholder world below
robot:
  urdf: ../../robots/panda/panda.urdf
  q0: [0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398]

world:
  obstacles:
    - {name: floor, type: plane, position: [0, 0, -0.02]}

tree:
  hand:
    type: map/link_point
    params: {link: panda_hand_tcp}
    children:
      reach:
        type: rmp/position_target
        params: {goal: [0.5, 0.25, 0.3], k_p: 20, k_d: 12, c: 0.05, m: 1}
  collision:
    type: map/collision
    params: {influence_radius: 0.3}
    children:
      avoid:
        type: rmp/collision_avoidance
        params: {form: rmpflow, r: 0.2}
  limits:
    type: rmp/joint_limits
  speed:
    type: rmp/velocity_limits
  posture:
    type: rmp/posture
    params: {goal: [0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398], metric: 0.02}
  guide:
    type: rmp/posture
    params:
      goal: [0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398]
      ik_link: panda_hand_tcp
      ik_position: [0.5, 0.25, 0.3]
      metric: 0.01
  joints:
    type: map/joint_subset
    children:
      damping: {type: rmp/damping, params: {eta: 1.0, metric: 0.02}}

simulation:
  duration: 6.0
  dt: 0.002
