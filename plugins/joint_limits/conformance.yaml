# Where the conformance battery (tests/conformance) instantiates this plugin: parents and parameters.
- {id: rmp/joint_limits, parent: robot:panda/panda.urdf, params: {nu_p: 1.0}}
- {id: rmp/joint_limits, parent: robot:planar_3link/planar_3link.urdf, params: {}}
- {id: rmp/joint_limits, parent: robot:mimic_gripper/mimic_gripper.urdf, params: {}}
