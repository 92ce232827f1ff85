# A calibration session (configs/calibration.yaml): the person imitates the robot for as
# long as it babbles, after a reaction delay, following the zone the robot last moved,
# with now and then a movement that imitates nothing (which babbling has to notice).
description: imitating the robot while it motor-babbles
world: ../worlds/buttons.yaml
steps:
  - imitate: 1800
    delay: 0.4
    distraction_rate: 0.02
