# Face calibration (thesis 3.1): Leo babbles its face region by region (the right eye and
# brow, the left eye and brow, the mouth) while the virtual human imitates it as people
# do: each region late, not always, sometimes only the mouth, and sometimes moving
# without imitating. Each region's contingency detector keeps the moments the person
# answered Leo; a network per region (mapper.face_nn) is fitted to them and saved to
# mappings/ beside this file (`face_calibration_result` events).
#   selfsim run configs/face_calibration.yaml     (about 5 simulated minutes)
description: Leo babbles its face while the virtual human imitates it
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
    params: {scenario: scenarios/face_calibration.yaml}
  - name: face_babbling
    type: actions.face_babbling
    params:
      graph: robots/leo/posegraph.yaml
      regions: [right_eye_brow, left_eye_brow, mouth]
      rounds: 5
      out: mappings/{robot}_{region}_face_nn.yaml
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
