robot:
  urdf: ../../robots/panda/panda.urdf
world:
  obstacles:
    - {name: fixture, type: mesh, file: meshes/bad_index.obj}
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
