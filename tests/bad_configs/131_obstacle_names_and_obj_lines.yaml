# Obstacle names that cannot label anything, and OBJ lines that are not geometry (they were skipped silently).
robot:
  urdf: ../../robots/planar_3link/planar_3link.urdf
world:
  obstacles:
    - {name: '', type: sphere, radius: 0.1, position: [1, 0, 0]}
    - {name: shelf/left, type: sphere, radius: 0.1, position: [1, 1, 0]}
    - {name: junk, type: mesh, file: meshes/junk_vertex.obj, position: [2, 0, 0]}
    - {name: hello, type: mesh, file: meshes/unknown_statement.obj, position: [2, 1, 0]}
tree:
  calm: {type: rmp/damping}
simulation: {duration: 0.1}
