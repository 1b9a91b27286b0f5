# Numbers written as numbers that do not fit: out of range, not of the wrong type.
robot:
  urdf: ../../robots/panda/panda.urdf
  q0: [0, 0, 0, -1.5, 0, 1.5, 1e999]
seed: 99999999999999999999999
tree:
  calm: {type: rmp/damping, params: {eta: 1e400}}
simulation: {duration: 0.1}
