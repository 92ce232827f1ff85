# Leo's body-map zones (systems/mapping/README.md): for each zone motor babbling trains, the
# joints it drives and the robot's prior guess of the suit channel that reads each one
# (joint = gain * (reading - offset); gain in radians per degree, negative where the
# channel turns the other way). The suit's real offsets, gains, bends and cross-talk are
# what babbling learns; the effector is the link where a learned map's error is measured
# (the index fingertip for an arm, so the wrist counts).
#
# Format
#   robot: NAME
#   zones:
#     ZONE:
#       effector: LINK                       (optional)
#       defaults: [{joint, channel, gain, offset (default 0)}, ...]   one per joint
#       extra_channels: [CHANNEL, ...]       (optional) further channels the map may read
robot: leo
zones:
  right_arm:
    effector: right_fingertip
    defaults:
      - {joint: right_shoulder_pitch, channel: right_shoulder.Xrotation, gain: -0.017453292519943295}
      - {joint: right_shoulder_roll, channel: right_shoulder.Zrotation, gain: -0.017453292519943295}
      - {joint: right_shoulder_yaw, channel: right_shoulder.Yrotation, gain: 0.017453292519943295}
      - {joint: right_elbow, channel: right_elbow.Xrotation, gain: -0.017453292519943295}
      - {joint: right_wrist_roll, channel: right_wrist.Yrotation, gain: 0.017453292519943295}
      - {joint: right_wrist_pitch, channel: right_wrist.Xrotation, gain: 0.017453292519943295}
  left_arm:
    effector: left_fingertip
    defaults:
      - {joint: left_shoulder_pitch, channel: left_shoulder.Xrotation, gain: -0.017453292519943295}
      - {joint: left_shoulder_roll, channel: left_shoulder.Zrotation, gain: 0.017453292519943295}
      - {joint: left_shoulder_yaw, channel: left_shoulder.Yrotation, gain: 0.017453292519943295}
      - {joint: left_elbow, channel: left_elbow.Xrotation, gain: -0.017453292519943295}
      - {joint: left_wrist_roll, channel: left_wrist.Yrotation, gain: 0.017453292519943295}
      - {joint: left_wrist_pitch, channel: left_wrist.Xrotation, gain: 0.017453292519943295}
  torso:
    effector: head
    defaults:
      - {joint: torso_pitch, channel: hips.Xrotation, gain: 0.017453292519943295}
      - {joint: torso_yaw, channel: hips.Yrotation, gain: 0.017453292519943295}
  head:
    effector: head
    defaults:
      - {joint: neck_pitch, channel: neck.Xrotation, gain: 0.017453292519943295}
      - {joint: neck_yaw, channel: neck.Yrotation, gain: 0.017453292519943295}
      - {joint: neck_roll, channel: neck.Zrotation, gain: 0.017453292519943295}
