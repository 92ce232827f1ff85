# Leo in the virtual world: the Motor System plays every movement of Leo's repertoire
# through the collision guard, then the Action System makes the blue button light up.
# The red button starts on and locks the blue one, so the robot first pushes red
# (unlock_button: achieving push_button's unmet precondition), then blue. Watch for
# movement_finished, button_toggled and activation_finished:
#   selfsim run configs/motor_demo.yaml
# The same with a separate motor controller over UDP: configs/motor_udp_demo.yaml.
description: Leo plays its repertoire and presses the blue button, in the virtual world, through the guard
seed: 1

plugins:
  load: [virtual_world, motor, collision_guard, virtual_robot, actions_buttons]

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
