# Where the conformance battery (tests/conformance) instantiates this plugin: parents and parameters.
- {id: map/frame_pose, parent: robot:panda/panda.urdf, params: {link: panda_hand_tcp, offset: [0.01, 0.02, 0.03], offset_rpy: [0.1, -0.2, 0.3], goal_position: [0.4, 0.1, 0.4], goal_rpy: [3.0, 0.2, -0.4]}}
- {id: map/frame_pose, parent: robot:panda/panda.urdf, params: {link: panda_hand_tcp, relative_to: panda_link3, goal_position: [0.1, 0, 0.2], goal_quaternion: [0.5, 0.5, 0.5, 0.5]}}
- {id: map/frame_pose, parent: robot:free_flyer/inspection_drone.urdf, params: {link: tool_tip, goal_position: [0.5, 0, 1], goal_quaternion: [0.5, 0.5, 0.5, 0.5]}}
- {id: map/frame_pose, parent: robot:planar_3link/planar_3link.urdf, params: {link: tool, relative_to: link1, goal_position: [0.2, 0.1, 0]}}
- {id: map/frame_pose, parent: robot:mimic_gripper/mimic_gripper.urdf, params: {link: right_finger, relative_to: link3, goal_position: [0.3, 0, 0], goal_quaternion: [0, 1, 0, 0]}}
