robot:
  urdf: ../../robots/panda/panda.urdf
tree:
  calm:
    type: rmp/damping
simulation:
  duration: 1.0
plugins:
  - ../../build/lib/rmpkit/plugins
  - plugins/librmpkit_my_policy.so
