robot:
  urdf: ../../robots/panda/panda.urdf
world:
  obstacles:
    - {name: fixture, type: mesh, file: meshes/two_vertices.stl}
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
