# Where the conformance battery (tests/conformance) instantiates this plugin: parents and parameters.
# map/collision without a world: the Panda's self-collision pairs (URDF cylinders as capsules: exact J̇ẏ).
- {id: map/collision, parent: robot:panda/panda.urdf, params: {influence_radius: 0.4}}
- {id: map/collision, parent: robot:panda/panda.urdf, params: {cylinders: enclosing_capsule, max_active_pairs: 8}}
- {id: map/collision, parent: robot:mimic_gripper/mimic_gripper.urdf, params: {influence_radius: 0.5, allowed: ["left_finger right_finger"]}}
# URDF cylinders kept as cylinders: their pairs (cylinder-cylinder, sphere-cylinder) go by the support functions.
- {id: map/collision, parent: robot:panda/panda.urdf, params: {influence_radius: 0.4, cylinders: cylinder}}
