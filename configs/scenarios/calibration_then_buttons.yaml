# As in the thesis's sessions: first the person imitates the robot while it motor-babbles
# (after a reaction delay, only in the zone the robot moves, with now and then a movement
# that imitates nothing), then does the button scenario (buttons.yaml). Needs a robot that
# publishes its JointState: configs/human_demo.yaml has Leo wiggling each zone in turn.
description: 40 s of imitating the robot, then the button scenario
world: ../worlds/buttons.yaml
steps:
  - imitate: 40
    delay: 0.4
    distraction_rate: 0.05
  - press: red
  - pause: 1.0
  - press: blue
    slip: 0.05
  - press: green
  - press_air: [0.55, 0.05, 0.10]
  - wave: 3
  - point: blue
  - face: surprise
    seconds: 1.5
