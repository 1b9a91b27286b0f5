# A line indented with a tab.
robot:
  urdf: ../../robots/planar_3link/planar_3link.urdf
tree:
	calm: {type: rmp/damping}
simulation: {duration: 0.1}
