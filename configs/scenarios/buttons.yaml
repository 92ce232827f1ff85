# The person at Leo's table (worlds/buttons.yaml): it unlocks blue by pushing red off, tries
# blue and slips off its cap (blue stays off: a failed press the robot can help with),
# presses green, pushes at nothing above the table, waves, points at blue and smiles.
# Needs no robot, so `selfsim bvh export scenarios/buttons.yaml OUT.bvh` can record it.
description: presses red, slips off blue, presses green, presses the air, waves, points at blue, smiles
world: ../worlds/buttons.yaml
steps:
  - press: red
  - pause: 1.0
  - press: blue
    slip: 0.05
  - press: green
  - press_air: [0.55, 0.05, 0.10]
  - wave: 3
  - point: blue
  - face: smile
    seconds: 2.0
