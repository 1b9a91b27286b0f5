# Where the conformance battery (tests/conformance) instantiates this plugin: parents and parameters.
- {id: rmp/position_target, parent: vector:3, params: {goal: [0.3, -0.1, 0.6]}}
- {id: rmp/position_target, parent: vector:3, params: {goal: [0.3, -0.1, 0.6], metric: directional, m_min: 0.2}}
- {id: rmp/orientation_target, parent: vector:3, params: {k_p: 10, metric: directional}}
