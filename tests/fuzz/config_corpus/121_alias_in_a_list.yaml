# Aliases inside lists: each error at its alias (a list entry, a list's value), the anchored value's place in a note.
robot:
  urdf: ../../robots/panda/panda.urdf
world:
  obstacles:
    - &ball {name: ball, type: sphere, radius: -0.1, position: &origin [0.5, 0, 0.3]}
    - *ball
    - {name: box, type: box, size: [0.1, 0.1], position: *origin}
tree:
  calm: {type: rmp/damping}
simulation: {duration: 0.1}
