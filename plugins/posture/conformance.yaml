# Where the conformance battery (tests/conformance) instantiates this plugin: parents and parameters.
- {id: rmp/posture, parent: robot:panda/panda.urdf, params: {}}
- {id: rmp/posture, parent: robot:planar_3link/planar_3link.urdf, params: {goal: [0.1, 0.2, 0.3], k_p: 5}}
- {id: rmp/posture, parent: robot:panda/panda.urdf, params: {ik_link: panda_hand_tcp, ik_position: [0.45, 0.2, 0.35], ik_orientation_rpy: [3.0, 0.3, 0.5], metric: 0.5}}
- {id: rmp/posture, parent: robot:mimic_gripper/mimic_gripper.urdf, params: {}}
