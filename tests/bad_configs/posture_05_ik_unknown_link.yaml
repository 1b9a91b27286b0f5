robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  guide:
    type: rmp/posture
    params: {ik_link: panda_hnd_tcp, ik_position: [0.45, 0.2, 0.35]}
simulation: {duration: 1}
