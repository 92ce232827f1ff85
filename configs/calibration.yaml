# Body-map calibration (thesis 3.2.2): Leo motor-babbles zone by zone while the virtual
# human imitates it. For each zone Leo wiggles the joints that matter, goes to each pose of
# the zone's basis set through the guard and holds it for 4 s; the end of each hold pairs
# the suit's reading with Leo's joints. Each zone's map (mapper.rbf_residual) is saved to
# mappings/ beside this file and scored on the zone's held-out poses against the linear
# baseline (`calibration_result` events).
#   selfsim calibrate configs/calibration.yaml --zone right_arm [--poses N] [--json]
#   selfsim run configs/calibration.yaml          (all three zones, about 6 simulated minutes)
description: Leo babbles its arms and torso while the virtual human imitates it
seed: 5

plugins:
  load: [virtual_world, virtual_human, motor, collision_guard, virtual_robot, mapping]

robot:
  model: robots/leo/leo.urdf

scheduler:
  rate_hz: 100
  clock: sim
  duration_s: 900   # a bound: the babbling ends the run when it is done

components:
  - name: world
    type: world.virtual
    params: {file: worlds/buttons.yaml}
  - name: human
    type: sensor.virtual_human
    params: {scenario: scenarios/calibration.yaml, rate_divisor: 2}
  - name: babbling
    type: actions.motor_babbling
    params:
      graph: robots/leo/posegraph.yaml
      zones_file: robots/leo/body_zones.yaml
      zones: [right_arm, left_arm, torso]
      mapper: rbf_residual
      out: mappings/{robot}_{zone}_{mapper}.yaml
      stop_at_end: true
  - name: motor
    type: motor.pose_graph
    params: {graph: robots/leo/posegraph.yaml}
  - name: guard
    type: guard.collision
    params: {world: world}
  - name: robot
    type: actuator.virtual_robot
    params: {world: world}
