robot:
  urdf: ../../robots/free_flyer/inspection_drone.urdf
  q0: [0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.5]
tree:
  tip:
    type: map/link_point
    params: {link: tool_tip}
    children:
      calm:
        type: rmp/damping
simulation:
  duration: 1.0
