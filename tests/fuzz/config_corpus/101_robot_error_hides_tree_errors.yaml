# Several independent mistakes: every one of them is reported, in file order.
robot:
  urdf: ../../robots/panda/panda.urdf
  floating_base: no way
world:
  obstacles:
    - {name: ball, type: sphere, position: [0.5, 0.0, 0.4]}
tree:
  hand:
    type: map/link_point
    params: {link: panda_link9}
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
