# Imitation mode (thesis 3.2.3): Leo mirrors the person. The virtual human plays the button
# scenario (presses, a slip, a wave, a point); its suit's readings are mapped onto Leo's
# joints by the body maps calibration learned (configs/imitation/, made by
#   selfsim calibrate configs/calibration.yaml --zone ZONE --out configs/imitation/leo_ZONE.yaml
# for this virtual human's suit), and motor.imitate moves Leo's arms and torso toward the
# mapped pose through the guard: what would hit the table is refused and held.
#   selfsim run configs/imitation.yaml
description: Leo mirrors the virtual human's arms and torso through the guard
seed: 3

plugins:
  load: [virtual_world, virtual_human, mapping, collision_guard, virtual_robot]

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
  - name: imitate
    type: motor.imitate
    params: {speed: 0.8}
  - name: guard
    type: guard.collision
    params: {world: world}
  - name: robot
    type: actuator.virtual_robot
    params: {world: world}
