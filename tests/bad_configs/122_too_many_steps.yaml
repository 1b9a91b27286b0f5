# duration / dt beyond what one run can take (the step count wrapped to a negative number, and the run did nothing).
robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  calm: {type: rmp/damping}
simulation:
  duration: 3
  dt: 1.0e-300
