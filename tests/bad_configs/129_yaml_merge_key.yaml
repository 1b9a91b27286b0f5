# A YAML merge key: yaml-cpp keeps '<<' as a key and merges nothing.
timing: &timing {duration: 0.2, dt: 0.01}
robot:
  urdf: ../../robots/planar_3link/planar_3link.urdf
tree:
  calm: {type: rmp/damping}
simulation:
  <<: *timing
