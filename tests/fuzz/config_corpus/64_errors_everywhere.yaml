# Several independent mistakes: every one of them is reported, in file order.
robot:
  urdf: ../../robots/panda/panda.urdf
  q0: [0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398, 0.0]
world:
  obstacles:
    - {name: ball, type: sphere, position: [0.5, 0.0, 0.4]}
tree:
  hand:
    type: map/link_point
    params: {link: panda_link_7}
    children:
      reach:
        type: rmp/spring_damper
        params: {goal: [0.45, 0.25, 0.35]}
  calm:
    type: rmp/damping
    weight: -1
simulation:
  duration: 1.0
  dt: 0.0
outputs:
  log_every: ten
seeds: 3
