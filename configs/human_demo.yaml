# The virtual human at Leo's table (sensors/virtual_human/README.md): it imitates Leo while Leo wiggles
# each zone of its body in turn, then presses red, slips off blue,
# presses green, presses the air, waves, points and shows surprise.
# Its hand and arm are bodies in the world, so
# its presses toggle the buttons (button_toggled events with agent: human); its suit and
# face are published on `mocap` and `face`, the script's ground truth on `human.truth`.
#   selfsim run configs/human_demo.yaml
description: the virtual human presses, slips, waves and imitates Leo
seed: 3

plugins:
  load: [virtual_world, virtual_human, motor, collision_guard, virtual_robot]

robot:
  model: robots/leo/leo.urdf

scheduler:
  rate_hz: 100
  clock: sim
  duration_s: 80

components:
  - name: world
    type: world.virtual
    params: {file: worlds/buttons.yaml}
  - name: human
    type: sensor.virtual_human
    params: {scenario: scenarios/calibration_then_buttons.yaml, stop_at_end: true}
  - name: motor
    type: motor.pose_graph
    params:
      graph: robots/leo/posegraph.yaml
      play: [wiggle_right_arm, wiggle_left_arm, wiggle_torso, wiggle_head, wiggle_right_arm, wiggle_left_arm,
             wiggle_torso, wiggle_head, wiggle_right_arm, wiggle_left_arm, wiggle_torso, wiggle_head]
  - name: guard
    type: guard.collision
    params: {world: world}
  - name: robot
    type: actuator.virtual_robot
    params: {world: world}
