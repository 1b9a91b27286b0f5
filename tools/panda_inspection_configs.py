#!/usr/bin/env python3
"""Writes the 7-DoF arm's inspection configurations, configs/inspection/panda{,_manual2d,_manual3d,_sota}.yaml:
the tank's wall panels, the tasks' chart goals and Cartesian probe positions, and the rotation goals as
quaternions are computed here. Edit this file, not the YAML, and run it from the repository root:
    tools/panda_inspection_configs.py
"""
import math
R = 0.7; d0 = 0.2; rp = R - d0           # wall radius, stand-off, probe radius (m)
arcs = [(-0.72, 0.35), (-0.24, 0.35), (0.24, 0.35), (0.72, 0.35), (0.0, 0.6), (0.48, 0.6)]
turns = [(0, 0), (0.3, 0), (-0.3, 0), (0, 0.3), (0, -0.3), (0.3, 0.3)]   # about the probe's z, then its y (rad)
def qmul(a, b):
    w1, x1, y1, z1 = a; w2, x2, y2, z2 = b
    return (w1*w2-x1*x2-y1*y2-z1*z2, w1*x2+x1*w2+y1*z2-z1*y2, w1*y2-x1*z2+y1*w2+z1*x2, w1*z2+x1*y2-y1*x2+z1*w2)
face = (math.sqrt(0.5), 0, 0, math.sqrt(0.5))   # probe z = S z (towards the wall), probe x = S y (up)
def quat(a, b):
    q = qmul(face, (math.cos(a/2), 0, 0, math.sin(a/2)))
    return qmul(q, (math.cos(b/2), 0, math.sin(b/2), 0))
def fmt(v): return ', '.join('%.10g' % x for x in v)
cart = []
for arc, h in arcs:
    th = arc / R
    cart += [round(rp*math.cos(th), 6), round(rp*math.sin(th), 6), h]
headers = {
 "ours": """# Surface inspection with task adaptation (Allenspach et al., RSS 2024) on the 7-DoF arm: the Panda stands on the
# axis of a vertical tank (inner wall radius 0.7 m, 24 wall panels in the world for collision avoidance) and visits
# six inspection poses on the inside of the wall with a probe that looks along the hand's x axis (a point 0.08 m
# along it). The operator (simulated, seeded) only pushes a joystick along the surface (arc, height) and in three
# rotation axes; the adapter infers which task they mean and raises its weights. A stand-off policy keeps the probe
# 0.2 m off the wall; collision avoidance keeps the arm off the wall, the floor and itself.
#   build/bin/rmpkit run configs/inspection/panda.yaml --out out/panda
# The free-flying robot's version of this mission: free_flyer.yaml. The tasks keep its layout: four along the arc at
# one height, two above; the arc positions are the free flyer's scaled to the arm's reach.""",
 "manual2d": """# The Manual 2D baseline of the inspection study on the 7-DoF arm: panda.yaml (read its header) with the operator's
# input along the surface also driving the probe directly, through rmp/operator_velocity on the chart (arc, height).
#   build/bin/rmpkit run configs/inspection/panda_manual2d.yaml""",
 "manual3d": """# The Manual 3D baseline of the inspection study on the 7-DoF arm: panda.yaml (read its header), but the operator's
# input is read in Cartesian x, y, z of the probe (H), the operator pushes straight towards each task's Cartesian
# position, and that input also drives the probe directly through rmp/operator_velocity.
#   build/bin/rmpkit run configs/inspection/panda_manual3d.yaml""",
 "sota": """# The "Sota" baseline (Khoramshahi & Billard 2019; adapter/ds_belief) on the 7-DoF arm's inspection mission of
# panda.yaml: the same arm, tank, six tasks, stand-off and operator, but H is the probe's Cartesian position and the
# simulated operator pushes straight towards each task's Cartesian probe position (`goals`); one dynamical system per
# task towards the same positions, beliefs from the real velocity.
#   build/bin/rmpkit run configs/inspection/panda_sota.yaml
# As for the free flyer (free_flyer_sota.yaml), the study runs it with rotation_length 0 (position beliefs) and as is.""",
}


def config(method):
  q0 = "[-1.2, -0.45, 0.0, -2.3, 0.0, 1.85, 0.785398]"   # near task 0; the first task's policies settle it
  out = []
  P = out.append
  P(headers[method])
  P("# Written by tools/panda_inspection_configs.py: edit that, not this file. Task i's probe position is")
  P("# (%g cos(arc/%g), %g sin(arc/%g), height) with (arc, height) of the chart targets below; heading i's goal is" % (rp, R, rp, R))
  P("# R_face R_z(a) R_y(b), R_face: probe z towards the wall, probe x up.")
  P("robot:")
  P("  urdf: ../../robots/panda/panda.urdf")
  P("  q0: %s" % q0)
  P("  collision_bodies:")
  P("    panda_link8:   # the hand (the URDF has no collision element for it) and the probe's body, behind its tip")
  P("      - {type: capsule, radius: 0.04, length: 0.16, position: [0, 0, 0.06], rpy: [1.5707963, 0, 0]}")
  P("      - {type: capsule, radius: 0.015, length: 0.05, position: [0.03, 0, 0.1034], rpy: [0, 1.5707963, 0]}")
  P("")
  P("world:")
  P("  obstacles:")
  P("    - {name: floor, type: plane, position: [0, 0, -0.01]}")
  n = 24
  half = math.pi / n
  for k in range(n):
      phi = 2*math.pi*k/n
      c = R + 0.025
      P("    - {name: wall%02d, type: box, position: [%.6f, %.6f, 0.6], rpy: [0, 0, %.6f], size: [0.05, %.4f, 1.2]}" %
        (k, c*math.cos(phi), c*math.sin(phi), phi, 2*R*math.tan(half)*1.05))
  P("")
  P("tree:")
  P("  chart:")
  P("    type: map/cylinder_chart")
  P("    params: {link: panda_hand_tcp, offset: [0.08, 0, 0], center: [0, 0], radius: %g, coordinates: [arc, height]}" % R)
  P("    children:")
  if method == "manual2d":
      P("      drive: {type: rmp/operator_velocity, params: {input: [0, 1], scale: [0.15, 0.15], gain: 4, metric: 10}}")
  for i, (arc, h) in enumerate(arcs):
      P("      task%d: {type: rmp/position_target, mission: true, group: position, weight: %s, params: {goal: [%g, %g], k_p: 1.5, k_d: 3.0, m: 10, tolerance: 0.01}}" % (i, "1.0" if i == 0 else "0.01", arc, h))
  P("  standoff:")
  P("    type: map/cylinder_chart")
  P("    params: {link: panda_hand_tcp, offset: [0.08, 0, 0], center: [0, 0], radius: %g, coordinates: [distance]}" % R)
  P("    children:")
  P("      keep: {type: rmp/spring_damper, params: {goal: [%g], k_p: 20, k_d: 9, metric: 20, tolerance: 0.005}}" % (-d0))
  P("  facing:")
  P("    type: map/surface_orientation")
  P("    params: {link: panda_hand_tcp, offset: [0.08, 0, 0], offset_rpy: [0, 1.5707963268, 0], surface: cylinder, center: [0, 0]}")
  for i, (a, b) in enumerate(turns):
      P("  heading%d:   # task %d: facing the wall, turned %g rad about the probe's z and %g rad about its y" % (i, i, a, b))
      P("    type: map/surface_orientation")
      P("    params: {link: panda_hand_tcp, offset: [0.08, 0, 0], offset_rpy: [0, 1.5707963268, 0], surface: cylinder, center: [0, 0], goal_quaternion: [%s]}" % fmt(quat(a, b)))
      P("    children:")
      P("      align: {type: rmp/orientation_target, mission: true, group: rotation, weight: %s, params: {k_p: 3, k_d: 4, m: 2, tolerance: 0.02}}" % ("1.0" if i == 0 else "0.01"))
  if method in ("manual3d", "sota"):
      P("  tool:")
      P("    type: map/link_point")
      P("    params: {link: panda_hand_tcp, offset: [0.08, 0, 0]}")
      if method == "manual3d":
          P("    children:")
          P("      drive: {type: rmp/operator_velocity, params: {input: [0, 1, 2], scale: [0.15, 0.15, 0.15], gain: 4, metric: 10}}")
  P("  collision:")
  P("    type: map/collision")
  P("    # The capsules of the upper arm and forearm reach past the elbow joint: these pairs across it are never apart")
  P("    # by much in the capsule model, but cannot meet on the real arm inside its joint limits.")
  P("    params: {influence_radius: 0.15, allowed: [panda_link2 panda_link4, panda_link3 panda_link5]}")
  P("    children:")
  P("      avoid: {type: rmp/collision_avoidance, params: {form: rmpflow, r: 0.08}}")
  P("  limits: {type: rmp/joint_limits, params: {metric: 0.1, zone: 0.2, barrier_metric: 1.0, barrier: 1.0}}")
  P("  posture: {type: rmp/posture, params: {goal: [0.0, -0.45, 0.0, -2.3, 0.0, 1.85, 0.785398], metric: 0.01}}")
  P("  calm: {type: rmp/damping, params: {eta: 1.0, metric: 0.05}}")
  P("")
  P("input_space:")
  if method in ("manual3d", "sota"):
      P("  nodes: [/tree/tool]")
      P("  scale: [0.15, 0.15, 0.15]")
  else:
      P("  nodes: [/tree/chart, /tree/facing]")
      P("  scale: [0.15, 0.15, 0.4, 0.4, 0.4]")
  P("")
  P("input:")
  P("  type: input/simulated_operator")
  P("  params:")
  P("    position_targets: [%s]" % ', '.join('/tree/chart/task%d' % i for i in range(6)))
  P("    rotation_targets: [%s]" % ', '.join('/tree/heading%d/align' % i for i in range(6)))
  P("    sequence: [1, 2, 3, 5, 4, 0]")
  if method in ("manual3d", "sota"):
      P("    goals: [%s]" % fmt(cart))
  P("    delay: 0.3")
  P("    noise: 0.05")
  P("    dead_zone: 0.05")
  P("")
  P("adapter:")
  if method == "sota":
      P("  type: adapter/ds_belief")
      P("  params:")
      P("    position_targets: [%s]" % ', '.join('/tree/chart/task%d' % i for i in range(6)))
      P("    rotation_targets: [%s]" % ', '.join('/tree/heading%d/align' % i for i in range(6)))
      P("    goals: [%s]" % fmt(cart))
      P("    epsilon: 3.0          # s/m^2, the paper's adaptation rate (as for the free flyer; 12, scaled by the arm's slower")
      P("                          # pushes, makes the beliefs swing between neighbouring tasks)")
      P("    gain: 0.5             # 1/s, f_k = -k (x - x*_k)")
      P("    rotation_gain: 0.75")
      P("    rotation_length: 0.7  # m/rad (the wall's radius)")
      P("    null_task: true")
      P("    alpha_min: 0.01")
  else:
      P("  type: adapter/task_adaptation")
      P("  params: {sigma: 0.6, group_sigma: [rotation=0.3], p_min: 0.05, sharpening: softmax, temperature: 0.02, rate: 2.0, hysteresis: 0.05, slow_speed: 0.03, goal_radius: 0.03}")
  P("")
  P("simulation:")
  P("  duration: 80.0")
  P("  dt: 0.002")
  P("  stop_after_input: 1.0")
  P("")
  P("outputs:")
  P("  log_every: 10")
  P("seed: 1")
  return '\n'.join(out) + '\n'


if __name__ == "__main__":
  for method, name in (("ours", "panda"), ("manual2d", "panda_manual2d"), ("manual3d", "panda_manual3d"),
                       ("sota", "panda_sota")):
    with open("configs/inspection/%s.yaml" % name, "w") as f:
      f.write(config(method))
