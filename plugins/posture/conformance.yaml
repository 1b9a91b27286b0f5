# Where the conformance battery (tests/conformance) instantiates this plugin: parents and parameters.
- {id: rmp/posture, parent: robot:panda/panda.urdf, params: {}}
- {id: rmp/posture, parent: robot:planar_3link/planar_3link.urdf, params: {goal: [0.1, 0.2, 0.3], k_p: 5}}
