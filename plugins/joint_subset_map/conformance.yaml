# Where the conformance battery (tests/conformance) instantiates this plugin: parents and parameters.
- {id: map/joint_subset, parent: robot:panda/panda.urdf, params: {}}
- {id: map/joint_subset, parent: robot:planar_3link/planar_3link.urdf, params: {joints: [joint3, joint1]}}
