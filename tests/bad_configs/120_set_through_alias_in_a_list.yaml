# --set below an alias that is a list entry: yaml-cpp cannot give that entry its own copy, so the change would reach
# the anchor too; an error, never a silent change of both (below an alias in a mapping, only that place changes).
robot:
  urdf: ../../robots/panda/panda.urdf
world:
  obstacles:
    - &ball {name: ball, type: sphere, radius: 0.1, position: [0.5, 0, 0.3]}
    - *ball
tree:
  calm: {type: rmp/damping}
simulation: {duration: 0.1}
