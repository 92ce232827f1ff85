# The button demo (configs/button_demo.yaml) with a real motion-capture driver in place of
# the live suit: Leo's suit readings come from a BVH recording of the scenario, played by
# sensor.bvh_file on the run's clock. The person in the virtual world is still the virtual
# human (the world needs a body to press its buttons), but Leo does not read its suit: its
# readings go to mocap.person, which nothing consumes. Record the take first (the same
# scenario, seed and component name as the demo's person, so the same motion):
#   selfsim bvh export configs/scenarios/button_demo.yaml configs/recordings/button_demo.bvh --seed 3
#   selfsim run configs/button_demo_bvh.yaml --quiet
# It gives the demo's outcomes (tests/integration/button_demo).
description: the button demo with Leo's suit readings played from a BVH recording (sensor.bvh_file)
seed: 3

plugins:
  load: [virtual_world, virtual_human, bvh, virtual_camera, vision, perception, belief, mapping, segmentation, matching, inference, motor, collision_guard, virtual_robot, actions_buttons]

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
    params: {scenario: scenarios/button_demo.yaml, stop_at_end: true, channel: mocap.person}
  - name: suit
    type: sensor.bvh_file
    params: {file: recordings/button_demo.bvh}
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
