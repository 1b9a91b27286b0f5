robot:
  urdf: ../../robots/panda/panda.urdf
world:
  obstacles:
    - {name: sliver, type: mesh, file: meshes/flat.obj, scale: [2, 2, 2]}
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
