# What the scripted camera sees: a red button that lights at 1 s, a lock 2 cm beside it
# (close, but another class: two beliefs), a blue block taken away at 1.5 s, two bad
# readings, and a gap of 1.5 s in which the camera delivers nothing.
objects:
  - {id: button_1, class: button, position: [0.30, 0.10, 0.0], colour: [5, 0.9, 0.8], lit: false}
  - {id: lock_1, class: lock, position: [0.32, 0.10, 0.0], colour: [220, 0.7, 0.6]}
  - {id: block_1, class: block, position: [0.00, 0.40, 0.0], colour: [230, 0.8, 0.7], until: 1.5}
changes:
  - {t: 1.0, object: button_1, lit: true}
glitches:
  - {t: 0.5, object: button_1, position: [.nan, 0, 0]}
  - {t: 0.7, object: lock_1, position: [500, 0, 0]}
gaps:
  - {from: 2.5, until: 4.0}
