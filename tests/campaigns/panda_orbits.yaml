# The configuration of the long-run campaign (rmpkit_campaign long-run, docs/testing.md#campaigns): the Panda holds
# its hand at a target while three obstacles move around it periodically (a ball orbiting the hand, a capsule going
# up and down beside the elbow, a box circling below the arm), within the avoidance's influence radius. Every period
# divides 4 s, so the world repeats every 4 s; the arm, pushed aside and back, settles into a motion of that period.
# The tree is that of tests/campaigns/panda_random_world.yaml.
#   build/bin/rmpkit run tests/campaigns/panda_orbits.yaml    # 40 s of it
robot:
  urdf: ../../robots/panda/panda.urdf
  q0: [0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398]

world:
  obstacles:
    - {name: floor, type: plane, position: [0, 0, -0.02]}
    - name: ball
      type: sphere
      radius: 0.05
      position: [0.5, 0.0, 0.45]
      motion: {type: circular, radius: 0.22, period: 4.0, axis: [0, 0, 1]}
    - name: pole
      type: capsule
      radius: 0.03
      length: 0.2
      position: [0.25, 0.3, 0.5]
      motion: {type: linear, amplitude: [0, 0, 0.15], period: 2.0}
    - name: crate
      type: box
      size: [0.1, 0.1, 0.1]
      position: [0.4, -0.3, 0.25]
      motion: {type: circular, radius: 0.1, period: 4.0, axis: [1, 0, 0], phase: 1.0}

tree:
  hand:
    type: map/link_point
    params: {link: panda_hand_tcp}
    children:
      reach:
        type: rmp/position_target
        params: {goal: [0.5, 0.0, 0.45], k_p: 20, k_d: 12, c: 0.05, m: 1}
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
      ik_position: [0.5, 0.0, 0.45]
      metric: 0.01
  joints:
    type: map/joint_subset
    children:
      damping: {type: rmp/damping, params: {eta: 1.0, metric: 0.02}}

simulation:
  duration: 40.0
  dt: 0.002
