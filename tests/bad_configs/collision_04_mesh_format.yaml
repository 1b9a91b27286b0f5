robot:
  urdf: ../../robots/panda/panda.urdf
world:
  obstacles:
    - {name: cube, type: mesh, file: meshes/cube.wrl}
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
