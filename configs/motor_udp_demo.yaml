# configs/motor_demo.yaml with the real-hardware driver: the guarded commands go over UDP
# to a motor controller, upsampled 4x on the driver's own thread; the controller's joint
# state comes back. The link is authenticated with a key file both ends share
# (configs/motor_link.key, not in the repository: make your own once). Then start the
# reference controller first, in another terminal:
#   selfsim motor-server --new-key configs/motor_link.key
#   selfsim motor-server --robot configs/robots/leo/leo.urdf --start-pose configs/robots/leo/posegraph.yaml --port 9750 --key configs/motor_link.key
#   selfsim run configs/motor_udp_demo.yaml
# The virtual world follows the measured joint state, so the buttons still respond.
description: Leo's repertoire and the blue button, driving a separate motor-server process over UDP
seed: 1

plugins:
  load: [virtual_world, motor, collision_guard, udp_motor, actions_buttons]

robot:
  model: robots/leo/leo.urdf

scheduler:
  rate_hz: 100
  clock: real
  duration_s: 75

components:
  - name: world
    type: world.virtual
    params: {file: worlds/buttons.yaml, world_view: true, follow: robot.joint_state}
  - name: buttons
    type: actions.buttons
    params: {goal: button_on, goal_parameters: {target: "@blue"}}
  - name: motor
    type: motor.pose_graph
    params:
      graph: robots/leo/posegraph.yaml
      speed: 0.6  # at most 0.67 of the limits: the guard checks the upsampler's peak (1.5x)
      play: [wave, point, reach, nod, shrug, wiggle_right_arm, wiggle_left_arm, wiggle_torso, wiggle_head,
             wiggle_right_eye_brow, wiggle_left_eye_brow, wiggle_mouth, wiggle_ears]
  - name: guard
    type: guard.collision
    params: {world: world, velocity_peak_factor: 1.5}  # actuator.udp_motor's upsampler peaks at 1.5x the mean
  - name: motors
    type: actuator.udp_motor
    params: {host: 127.0.0.1, port: 9750, upsample: 4, key: motor_link.key}  # relative to this file
