# A face calibration session (configs/face_calibration.yaml): the person imitates the
# robot for as long as it babbles its face. The face follows region by region, each
# region after its own delay and only now and then (sensor.virtual_human's
# face_imitation), and moves on its own at times; the body stays still.
description: imitating the robot's face while it babbles it
world: ../worlds/buttons.yaml
steps:
  - imitate: 1800
    delay: 0.4
    distraction_rate: 0
