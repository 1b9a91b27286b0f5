# An alias inside the value of its own anchor: a node that contains itself (every walk over it would not end).
robot:
  urdf: ../../robots/planar_3link/planar_3link.urdf
tree: &t
  calm: {type: rmp/damping}
  again: {type: map/identity, children: *t}
simulation: {duration: 0.1}
