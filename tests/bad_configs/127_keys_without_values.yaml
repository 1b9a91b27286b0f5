# A key without a value is never a request for the default.
robot:
  urdf: ../../robots/planar_3link/planar_3link.urdf
tree:
  calm: {type: rmp/damping, params: {eta: }}
simulation:
  duration: 0.1
  dt: ~
