robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  guide:
    type: rmp/posture
    params:
      ik_link: panda_hand_tcp
      ik_position: [1.5, 0.0, 0.4]
      ik_orientation_rpy: [3.14159, 0.0, 0.0]
simulation: {duration: 1}
