robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
input:
  type: input/keyboard
  param: {rate: 10}
