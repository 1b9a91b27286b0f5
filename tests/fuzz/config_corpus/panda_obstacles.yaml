# The Panda's hand reaches past a table, a post, a wedge (an STL mesh) and a ball that swings through the
# arm's path, avoiding them and itself (map/collision + rmp/collision_avoidance).
#   build/bin/rmpkit run configs/examples/panda_obstacles.yaml
#   build/bin/rmpkit describe configs/examples/panda_obstacles.yaml    # lists the pairs that are checked
robot:
  urdf: ../../robots/panda/panda.urdf
  q0: [0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398]
  # Per-link override: the hand flange as one capsule instead of the URDF's elements.
  collision_bodies:
    panda_link7:
      - {type: capsule, radius: 0.05, length: 0.08, position: [0, 0, 0.05]}

world:
  obstacles:
    - {name: table, type: box, position: [0.55, 0.0, 0.1], size: [0.4, 0.8, 0.04]}
    - {name: floor, type: plane, position: [0, 0, -0.01]}
    - {name: post, type: cylinder, position: [0.45, -0.25, 0.35], radius: 0.03, length: 0.5}
    - {name: wedge, type: mesh, file: meshes/wedge.stl, position: [0.3, 0.35, 0.12]}
    - name: ball
      type: sphere
      radius: 0.06
      position: [0.45, 0.0, 0.5]
      motion: {type: linear, amplitude: [0.0, 0.35, 0.0], period: 4.0, phase: 0.0}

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
  posture:
    type: rmp/posture
    params: {goal: [0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398], metric: 0.02}
  joints:
    type: map/joint_subset
    children:
      damping: {type: rmp/damping, params: {eta: 1.0, metric: 0.02}}

simulation:
  duration: 7.0
  dt: 0.002

outputs:
  log_every: 10
