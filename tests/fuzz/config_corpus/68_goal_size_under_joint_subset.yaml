robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  shoulder:
    type: map/joint_subset
    params: {joints: [panda_joint1, panda_joint2]}
    children:
      posture:
        type: rmp/spring_damper
        params: {goal: [0.0, -0.5, 0.0]}
simulation:
  duration: 1.0
