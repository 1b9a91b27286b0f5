# Where the conformance battery (tests/conformance) instantiates this plugin: parents and parameters.
- {id: rmp/spring_damper, parent: vector:3, params: {goal: [0.4, -0.2, 0.5], k_p: 20, k_d: 9, metric: 2}}
- {id: rmp/spring_damper, parent: robot:panda/panda.urdf, params: {goal: [0, -0.8, 0, -2.3, 0, 1.6, 0.8]}}
