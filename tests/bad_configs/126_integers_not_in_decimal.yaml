# Integers with a leading zero (8 to yaml-cpp, 10 to YAML 1.2) or in hexadecimal are refused, decimals kept.
robot:
  urdf: ../../robots/planar_3link/planar_3link.urdf
seed: 010
tree:
  calm: {type: rmp/damping}
outputs: {log_every: 0x10}
simulation: {duration: 0.1}
