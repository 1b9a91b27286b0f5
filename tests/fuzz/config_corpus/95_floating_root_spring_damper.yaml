robot:
  urdf: ../../robots/free_flyer/inspection_drone.urdf
tree:
  home:
    type: rmp/spring_damper
    params: {goal: [0, 0, 1, 0, 0, 0]}
simulation:
  duration: 0.01
  dt: 0.001
