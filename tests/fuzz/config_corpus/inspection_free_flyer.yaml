# Surface inspection with task adaptation (Allenspach et al., RSS 2024): the free-flying inspection robot visits
# six inspection poses on the outside of a vertical tank (a cylinder of radius 1 m around the z axis). The operator
# (simulated, seeded) only pushes a joystick along the surface (arc, height) and in three rotation axes; the
# adapter infers which task they mean and raises its weights. A stand-off policy keeps the tool 0.3 m off the wall.
#   build/bin/rmpkit run configs/inspection/free_flyer.yaml --out out/inspection
# summary.json's "input" object lists every transition: convergence times of the position and rotation parts,
# time to reach the pose, the operator's effort and direction changes.
robot:
  urdf: ../../robots/free_flyer/inspection_drone.urdf
  # At task 0: the tool tip 1.3 m from the axis at angle -1.2 rad, height 1 m, facing the wall.
  q0: [0.670362, -1.724272, 1.0, 0.56464247, 0, 0, 0.82533561]

tree:
  # The tool tip on the tank's surface chart: arc length v_S = R θ and height z (m).
  chart:
    type: map/cylinder_chart
    params: {link: tool_tip, center: [0, 0], radius: 1.0, theta0: 0.0, coordinates: [arc, height]}
    children:
      task0: {type: rmp/position_target, mission: true, group: position, weight: 1.0, params: {goal: [-1.2, 1.0], k_p: 1.5, k_d: 3.0, m: 10, tolerance: 0.01}}
      task1: {type: rmp/position_target, mission: true, group: position, weight: 0.01, params: {goal: [-0.4, 1.0], k_p: 1.5, k_d: 3.0, m: 10, tolerance: 0.01}}
      task2: {type: rmp/position_target, mission: true, group: position, weight: 0.01, params: {goal: [0.4, 1.0], k_p: 1.5, k_d: 3.0, m: 10, tolerance: 0.01}}
      task3: {type: rmp/position_target, mission: true, group: position, weight: 0.01, params: {goal: [1.2, 1.0], k_p: 1.5, k_d: 3.0, m: 10, tolerance: 0.01}}
      task4: {type: rmp/position_target, mission: true, group: position, weight: 0.01, params: {goal: [0.0, 1.8], k_p: 1.5, k_d: 3.0, m: 10, tolerance: 0.01}}
      task5: {type: rmp/position_target, mission: true, group: position, weight: 0.01, params: {goal: [0.8, 1.8], k_p: 1.5, k_d: 3.0, m: 10, tolerance: 0.01}}
  # Keeps the tool 0.3 m from the surface whatever the task (not a mission policy: never reweighted).
  standoff:
    type: map/cylinder_chart
    params: {link: tool_tip, center: [0, 0], radius: 1.0, coordinates: [distance]}
    children:
      keep: {type: rmp/spring_damper, params: {goal: [0.3], k_p: 20, k_d: 9, metric: 20, tolerance: 0.005}}
  # The tool's orientation in the local surface frame (x along the arc, y up, z out of the wall): H's rotation part.
  facing:
    type: map/surface_orientation
    params: {link: tool_tip, surface: cylinder, center: [0, 0]}
  heading0:   # task 0: facing the wall, turned 0 rad about the tool's z and 0 rad about its y
    type: map/surface_orientation
    params: {link: tool_tip, surface: cylinder, center: [0, 0], goal_quaternion: [0.5, -0.5, 0.5, 0.5]}
    children:
      align: {type: rmp/orientation_target, mission: true, group: rotation, weight: 1.0, params: {k_p: 3, k_d: 4, m: 2, tolerance: 0.02}}
  heading1:   # task 1: facing the wall, turned 0.3 rad about the tool's z and 0 rad about its y
    type: map/surface_orientation
    params: {link: tool_tip, surface: cylinder, center: [0, 0], goal_quaternion: [0.4196664727, -0.4196664727, 0.5691046052, 0.5691046052]}
    children:
      align: {type: rmp/orientation_target, mission: true, group: rotation, weight: 0.01, params: {k_p: 3, k_d: 4, m: 2, tolerance: 0.02}}
  heading2:   # task 2: facing the wall, turned -0.3 rad about the tool's z and 0 rad about its y
    type: map/surface_orientation
    params: {link: tool_tip, surface: cylinder, center: [0, 0], goal_quaternion: [0.5691046052, -0.5691046052, 0.4196664727, 0.4196664727]}
    children:
      align: {type: rmp/orientation_target, mission: true, group: rotation, weight: 0.01, params: {k_p: 3, k_d: 4, m: 2, tolerance: 0.02}}
  heading3:   # task 3: facing the wall, turned 0 rad about the tool's z and 0.3 rad about its y
    type: map/surface_orientation
    params: {link: tool_tip, surface: cylinder, center: [0, 0], goal_quaternion: [0.4196664727, -0.5691046052, 0.5691046052, 0.4196664727]}
    children:
      align: {type: rmp/orientation_target, mission: true, group: rotation, weight: 0.01, params: {k_p: 3, k_d: 4, m: 2, tolerance: 0.02}}
  heading4:   # task 4: facing the wall, turned 0 rad about the tool's z and -0.3 rad about its y
    type: map/surface_orientation
    params: {link: tool_tip, surface: cylinder, center: [0, 0], goal_quaternion: [0.5691046052, -0.4196664727, 0.4196664727, 0.5691046052]}
    children:
      align: {type: rmp/orientation_target, mission: true, group: rotation, weight: 0.01, params: {k_p: 3, k_d: 4, m: 2, tolerance: 0.02}}
  heading5:   # task 5: facing the wall, turned 0.3 rad about the tool's z and 0.3 rad about its y
    type: map/surface_orientation
    params: {link: tool_tip, surface: cylinder, center: [0, 0], goal_quaternion: [0.3299081412, -0.5, 0.6254283479, 0.5]}
    children:
      align: {type: rmp/orientation_target, mission: true, group: rotation, weight: 0.01, params: {k_p: 3, k_d: 4, m: 2, tolerance: 0.02}}
  calm: {type: rmp/damping, params: {eta: 1.0, metric: 0.05}}

# H: the surface chart's (arc, height) and the three rotation coordinates of the tool in the surface frame.
input_space:
  nodes: [/tree/chart, /tree/facing]
  scale: [0.3, 0.3, 0.4, 0.4, 0.4]   # K: m/s along the surface, rad/s in rotation, for a full push

input:
  type: input/simulated_operator
  params:
    position_targets: [/tree/chart/task0, /tree/chart/task1, /tree/chart/task2, /tree/chart/task3, /tree/chart/task4, /tree/chart/task5]
    rotation_targets: [/tree/heading0/align, /tree/heading1/align, /tree/heading2/align, /tree/heading3/align, /tree/heading4/align, /tree/heading5/align]
    sequence: [1, 2, 3, 5, 4, 0]
    delay: 0.3
    noise: 0.05
    dead_zone: 0.05

adapter:
  type: adapter/task_adaptation
  params: {sigma: 1.0, group_sigma: [rotation=0.3], p_min: 0.05, sharpening: softmax, temperature: 0.02, rate: 2.0, hysteresis: 0.05}

simulation:
  duration: 80.0
  dt: 0.002

outputs:
  log_every: 10
seed: 1
