# The thesis's button trials (chapter 6) for configs/button_demo.yaml, at Leo's table
# (worlds/buttons.yaml: red starts on and locks blue). Each press is one trial for Leo;
# the pauses leave Leo the time to help (and to hold off) before the person goes on.
#   1. presses the air above the table: no button there, Leo ignores it
#   2. presses green: it lights, Leo acknowledges with a nod
#   3. presses blue while red still locks it: nothing happens, Leo pushes red (off) and
#      holds off so the person can finish
#   4. presses blue, now unlocked, but the hand slips off its cap: blue stays off, Leo
#      presses it
#   5. waves: none of Leo's actions performs a wave, Leo ignores it
# (Green is at the edge of Leo's reach: Leo's push there is refused by the guard, so the
# press Leo redoes is on blue.)
description: presses the air, presses green, presses blue while red locks it, slips off blue, waves
world: ../worlds/buttons.yaml
steps:
  - pause: 1.5
  - press_air: [0.55, 0.05, 0.10]
  - pause: 3.0
  - press: green
  - pause: 4.0
  - press: blue
  - pause: 12.0
  - press: blue
    slip: 0.05
  - pause: 9.0
  - wave: 3
  - pause: 3.0
