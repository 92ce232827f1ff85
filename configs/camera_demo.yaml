# configs/motor_demo.yaml seen through an overhead camera: the robot presses red (off)
# and then blue (on) in the virtual world; sensor.virtual_camera renders the table, the
# buttons and the human's hand, percept.vision segments each frame into percept data,
# the percept tree and the Belief System turn them into beliefs for each button (class,
# colour, position, lit state and its history) and for the hand. Watch the belief events:
#   selfsim run configs/camera_demo.yaml
# One frame with the detections drawn on it:
#   selfsim camera snapshot configs/camera_demo.yaml frame.png
# For a recorded video of the run, replace the camera with
#   {name: camera, type: sensor.opencv_camera, params: {file: VIDEO, calibration: cameras/overhead.yaml, rate_divisor: 10}}
# For speed without rendering: set ground_truth: true on the camera and drop percept.vision.
# The camera leaves Leo out of the picture (robot: false): with Leo drawn, its finger
# splits the red button's blob in two while pressing it and its hand hides green during
# the point, and the vision chain does not yet merge a blob's pieces, so red's belief
# would be split. Set robot: true to see Leo's arm hide the buttons.
description: Leo presses red and blue in the virtual world, seen through the overhead camera into beliefs
seed: 1

plugins:
  load: [virtual_world, motor, collision_guard, virtual_robot, actions_buttons, virtual_camera, vision, perception, belief]

robot:
  model: robots/leo/leo.urdf

scheduler:
  rate_hz: 100
  clock: sim
  duration_s: 75

components:
  - name: world
    type: world.virtual
    params: {file: worlds/buttons.yaml, world_view: true}
  - name: camera
    type: sensor.virtual_camera
    params: {world: world, calibration: cameras/overhead.yaml, noise: 3.0, rate_divisor: 10, robot: false}
  - name: vision
    type: percept.vision
    params: {calibration: cameras/overhead.yaml, input: camera.image, output: percepts}
  - name: perception
    type: percept.tree
    params: {file: camera_demo/tree.yaml, inputs: [percepts], output: collections, stale_after_s: 1.0, sensors: [camera]}
  - name: beliefs
    type: belief.system
    params: {input: collections, output: beliefs, max_distance: 0.06, cull_after_s: 1.0, move_threshold: 0.05, history: 1024}
  - name: buttons
    type: actions.buttons
    params: {goal: button_on, goal_parameters: {target: "@blue"}}
  - name: motor
    type: motor.pose_graph
    params:
      graph: robots/leo/posegraph.yaml
      play: [wave, point, reach, nod, shrug, wiggle_right_arm, wiggle_left_arm, wiggle_torso, wiggle_head,
             wiggle_right_eye_brow, wiggle_left_eye_brow, wiggle_mouth, wiggle_ears]
  - name: guard
    type: guard.collision
    params: {world: world}
  - name: robot
    type: actuator.virtual_robot
    params: {world: world}
