robot:
  urdf: ../../robots/panda/panda.urdf
world:
  obstacles:
    - name: fixture
      type: mesh
      file: meshes/fixture.stl
      position: [0.5, 0.0, 0.0]
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
