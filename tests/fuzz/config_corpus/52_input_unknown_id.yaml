robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  calm:
    type: rmp/damping
input:
  type: input/joystick
simulation:
  duration: 1.0
