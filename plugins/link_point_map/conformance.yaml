# Where the conformance battery (tests/conformance) instantiates this plugin: parents and parameters.
- {id: map/link_point, parent: robot:panda/panda.urdf, params: {link: panda_hand_tcp, offset: [0.01, 0.02, 0.03]}}
- {id: map/link_point, parent: robot:free_flyer/inspection_drone.urdf, params: {link: tool_tip}}
- {id: map/link_point, parent: robot:planar_3link/planar_3link.urdf, params: {link: link2}}
- {id: map/link_point, parent: robot:panda/panda.urdf, params: {link: panda_hand_tcp, offset: [0, 0, 0.05], relative_to: panda_link3}}
- {id: map/link_point, parent: robot:free_flyer/inspection_drone.urdf, params: {link: tool_tip, relative_to: base_link}}
- {id: map/link_point, parent: robot:mimic_gripper/mimic_gripper.urdf, params: {link: right_finger, offset: [0.05, 0.01, 0]}}
