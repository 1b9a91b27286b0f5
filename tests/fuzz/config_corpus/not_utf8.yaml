# A node name in Latin-1, not UTF-8: café.
robot:
  urdf: ../../robots/planar_3link/planar_3link.urdf
tree:
  café: {type: rmp/damping}
simulation: {duration: 0.1}
