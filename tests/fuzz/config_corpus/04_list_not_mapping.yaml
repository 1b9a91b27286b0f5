- robot:
    urdf: ../../robots/panda/panda.urdf
- tree:
    calm:
      type: rmp/damping
- simulation:
    duration: 1.0
