# Recognition (thesis 3.2.4-3.2.5): Leo watches the virtual human at the button table and
# says, while the person moves, which of its own movements the person is performing. The
# person's suit is mapped onto Leo's joints by the body maps calibration learned
# (configs/imitation/); segmenter.pause cuts the mapped hands and head at pauses;
# matcher.dtw and matcher.movement_axis (the thesis's) each judge every chunk against Leo's
# own movements, which they build from the pose graph motor.pose_graph plays. Leo itself
# does not move.
#   selfsim run configs/recognition.yaml
description: Leo recognises the virtual human's presses, wave and point as its own push, wave and point
seed: 3

plugins:
  load: [virtual_world, virtual_human, mapping, motor, segmentation, matching]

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
  - name: human
    type: sensor.virtual_human
    params: {scenario: scenarios/buttons.yaml, stop_at_end: true}
  - name: body_map
    type: mapper.rbf_residual
    params:
      mappings: [imitation/leo_right_arm.yaml, imitation/leo_left_arm.yaml, imitation/leo_torso.yaml]
  - name: segmenter
    type: segmenter.pause
  - name: dtw
    type: matcher.dtw
  - name: axis
    type: matcher.movement_axis
    params: {output: human.recognition.axis}
  - name: motor
    type: motor.pose_graph
    params: {graph: robots/leo/posegraph.yaml}
