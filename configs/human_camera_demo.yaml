# The virtual human (scenarios/buttons.yaml) seen through the rendered overhead camera:
# its hand hides the red button while it presses it, and percept.vision finds the hand.
#   selfsim camera snapshot configs/human_camera_demo.yaml press.png --tick 140
description: the virtual human seen through the overhead camera
seed: 3
plugins:
  load: [virtual_world, virtual_human, virtual_camera, vision]
scheduler: {rate_hz: 100, clock: sim, duration_s: 30}
components:
  - {name: world, type: world.virtual, params: {file: worlds/buttons.yaml, robot: false}}
  - {name: human, type: sensor.virtual_human, params: {scenario: scenarios/buttons.yaml, stop_at_end: true}}
  - {name: camera, type: sensor.virtual_camera, params: {world: world, calibration: cameras/overhead.yaml, noise: 3.0}}
  - {name: vision, type: percept.vision, params: {calibration: cameras/overhead.yaml, input: camera.image, output: percepts}}
