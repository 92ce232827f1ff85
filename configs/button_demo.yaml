# The button demonstration (thesis chapter 6): Leo watches the virtual human at the button
# table through its motion-capture suit, maps the suit onto its own joints with the body
# maps calibration learned (configs/imitation/), cuts the person's hands and head at pauses,
# recognises the chunks as its own movements (matcher.dtw), infers which of its own button
# actions the person is doing, judges that action's goal in a simulation context filled
# with the person's parameters, and helps: it presses a button whose press slipped, pushes
# the lock off a locked button and holds off, nods at a success and ignores what fits none
# of its actions. The trials are configs/scenarios/button_demo.yaml.
#
# Leo knows the world only through its sensors and what it was told: the overhead camera's
# vision makes the beliefs (buttons by colour, lit or not), configs/task/buttons.yaml says
# that red is the lock of blue, and the person's hand is where the body map puts the
# person's mapped right hand, placed where the person stands (belief.system's
# human_frame). The virtual world is only the simulation Leo and the person act in.
#   scripts/demo          (or: selfsim run configs/button_demo.yaml)
description: Leo infers the person's button presses from their motion and helps when they fail
seed: 3

plugins:
  load: [virtual_world, virtual_human, virtual_camera, vision, perception, belief, mapping, segmentation, matching, inference, motor, collision_guard, virtual_robot, actions_buttons]

robot:
  model: robots/leo/leo.urdf

scheduler:
  rate_hz: 100
  clock: sim
  duration_s: 60

components:
  - name: world
    type: world.virtual
    params: {file: worlds/buttons.yaml}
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
    params: {input: collections, output: beliefs, max_distance: 0.06, cull_after_s: 1.0, history: 1024,
             world_view: true, task_knowledge: task/buttons.yaml}
  - name: human
    type: sensor.virtual_human
    params: {scenario: scenarios/button_demo.yaml, stop_at_end: true}
  - name: body_map
    type: mapper.rbf_residual
    params:
      mappings: [imitation/leo_right_arm.yaml, imitation/leo_left_arm.yaml, imitation/leo_torso.yaml]
  - name: segmenter
    type: segmenter.pause
  - name: matcher
    type: matcher.dtw
  - name: inference
    type: infer.help
  - name: buttons
    type: actions.buttons
  - name: motor
    type: motor.pose_graph
    params: {graph: robots/leo/posegraph.yaml}
  - name: guard
    type: guard.collision
    params: {world: world}
  - name: robot
    type: actuator.virtual_robot
    params: {world: world}
