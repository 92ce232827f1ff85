# The Perception and Belief Systems on scripted sensors: a camera and motion capture
# post percept data, the percept tree evaluates each datum, the Belief System merges
# the collections into beliefs. Watch the belief events:
#   selfsim run configs/perception_demo.yaml
description: Scripted percepts through the percept tree into beliefs, on the simulated clock
seed: 3

plugins:
  load: [scripted_percepts, perception, belief]

scheduler:
  rate_hz: 50
  clock: sim
  duration_s: 5

components:
  - name: camera
    type: sensor.scripted_percepts
    params: {scenario: perception_demo/camera.yaml, channel: percepts.camera, noise: 0.002}
  - name: mocap
    type: sensor.scripted_percepts
    params: {scenario: perception_demo/mocap.yaml, channel: percepts.mocap}
  - name: perception
    type: percept.tree
    params:
      file: perception_demo/tree.yaml
      inputs: [percepts.camera, percepts.mocap]
      output: collections
      stale_after_s: 0.5
      sensors: [camera, mocap]
  - name: beliefs
    type: belief.system
    params: {input: collections, output: beliefs, max_distance: 0.1, cull_after_s: 0.5}
