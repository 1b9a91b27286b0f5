robot:
  urdf: ../../robots/planar_3link/planar_3link.urdf
  q0: 0.5
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
