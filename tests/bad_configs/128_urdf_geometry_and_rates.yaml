# Collision geometry urdfdom cannot read (it drops the body without a word), rates and masses out of range.
robot:
  urdf: urdf/bad_geometry.urdf
tree:
  calm: {type: rmp/damping}
simulation: {duration: 0.1}
