robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  guide:
    type: rmp/posture
    params: {ik_link: panda_hand_tcp, metric: 0.5}
simulation: {duration: 1}
