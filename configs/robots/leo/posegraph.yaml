# Leo's pose graph: the Motor System's repertoire (systems/motor/README.md, thesis 1.4.4).
#
# Format
#   rest: POSE                 the pose the robot starts from and returns to
#   poses:                     fixed poses: NAME: {JOINT: VALUE, ...} -- joints not named keep
#                              the rest pose's values (the rest pose's own: 0, within the
#                              limits) -- or
#                              NAME: {base: OTHER, joints: {...}} to start from another pose
#   blended:                   blended poses: NAME: {parameters: {P: [LOWER, UPPER], ...},
#                              base: POSE, examples: [{at: [P values], joints: {...}}, ...]}
#                              mixed by radial basis functions (r^3 plus a linear term): exact at
#                              every example; parameters outside the ranges are refused
#   babbling:                  ZONE: [POSE, ...], the basis set motor babbling picks from
#   held_out:                  ZONE: [POSE, ...], poses babbling never uses, to check a learned
#                              body map on (selfsim calibrate)
#   movements:                 NAME: {zone, doc, contacts: [LINK...], path: [STEP...]}
#                              STEP: POSE or {pose, duration (s, a minimum), hold (s),
#                              interpolation: minimum_jerk | smooth | linear}
#                              contacts: links that may touch the movement's target object
#
# Every value is in radians (revolute) or metres (prismatic); the frame and the joints are
# described in README.md beside this file. A step takes longer than its duration when a
# joint's velocity limit needs it (the Motor System's speed parameter, 0.8 by default).
#
# The push examples were fitted by inverse kinematics: the right index fingertip above
# (z = 0.07) and on (z = 0.021, 9 mm into a button whose cap top is at z = 0.03) a 5 x 5
# grid of table points, the finger within about 10 degrees of vertical. The open examples
# were fitted the same way (the fingertip's position by damped least squares on the torso
# pitch and the right arm's seven joints, from the push blend nearest the target), on a
# 3 x 4 grid of door positions; the finger stays within 11 degrees of vertical.

rest: rest

poses:
  # Ready: forearms forward above the table, hands relaxed (the zero configuration hangs the
  # hands below the table-top plane beside the pedestal, where no arm movement can start).
  rest: {right_shoulder_pitch: 0.2, right_elbow: 1.25, left_shoulder_pitch: 0.2, left_elbow: 1.25, right_wrist_roll: 0.6,
         left_wrist_roll: 0.6}
  # --- right arm -----------------------------------------------------------------------
  push_hand: {right_thumb_yaw: 0.6, right_thumb_flex: 1.0, right_middle: 1.5, right_ring: 1.5}
  point_right: {base: push_hand, joints: {torso_pitch: 0.1, right_shoulder_pitch: 1.35, right_shoulder_roll: 0.25,
                right_shoulder_yaw: 0.2, right_elbow: 0.15, right_wrist_roll: 0.3}}
  wave_up: {right_shoulder_pitch: 0.6, right_shoulder_roll: 1.2, right_shoulder_yaw: -0.3, right_elbow: 1.5,
            right_wrist_roll: -0.3}
  wave_out: {base: wave_up, joints: {right_shoulder_yaw: -0.75}}
  wave_in: {base: wave_up, joints: {right_shoulder_yaw: 0.1}}
  # --- both arms ---------------------------------------------------------------------
  reach_out: {torso_pitch: 0.25, right_shoulder_pitch: 1.2, right_shoulder_roll: 0.2, right_elbow: 0.35,
              left_shoulder_pitch: 1.2, left_shoulder_roll: 0.2, left_elbow: 0.35, right_wrist_roll: -0.6,
              left_wrist_roll: -0.6, neck_pitch: 0.15}
  shrug_up: {right_shoulder_roll: 0.45, left_shoulder_roll: 0.45, right_elbow: 1.5, left_elbow: 1.5,
             right_shoulder_yaw: -0.5, left_shoulder_yaw: -0.5, right_wrist_roll: -1.2, left_wrist_roll: -1.2,
             neck_roll: 0.2, right_brow_inner: 0.01, left_brow_inner: 0.01, right_brow_middle: 0.008,
             left_brow_middle: 0.008, right_mouth_corner_raise: -0.005, left_mouth_corner_raise: -0.005}
  # --- head ----------------------------------------------------------------------------
  nod_down: {neck_pitch: 0.15, head_pitch: 0.15}
  nod_up: {neck_pitch: -0.1, head_pitch: -0.1}
  # --- wiggles: a small motion of one zone, so a person sees which joints it is --------
  wiggle_right_arm_a: {right_shoulder_pitch: 0.5, right_shoulder_roll: 0.35, right_elbow: 0.6}
  wiggle_right_arm_b: {right_shoulder_pitch: 0.3, right_shoulder_roll: 0.15, right_elbow: 0.9}
  wiggle_left_arm_a: {left_shoulder_pitch: 0.5, left_shoulder_roll: 0.35, left_elbow: 0.6}
  wiggle_left_arm_b: {left_shoulder_pitch: 0.3, left_shoulder_roll: 0.15, left_elbow: 0.9}
  wiggle_torso_a: {torso_yaw: 0.25, torso_pitch: 0.1}
  wiggle_torso_b: {torso_yaw: -0.25, torso_pitch: 0.0}
  wiggle_head_a: {neck_yaw: 0.35, neck_roll: 0.15}
  wiggle_head_b: {neck_yaw: -0.35, neck_roll: -0.15}
  wiggle_right_eye_brow_a: {right_brow_inner: 0.01, right_brow_middle: 0.01, right_brow_outer: 0.01, right_upper_eyelid: 1.1,
                            right_lower_eyelid: -0.6}
  wiggle_right_eye_brow_b: {right_brow_inner: -0.006, right_brow_middle: -0.004, right_upper_eyelid: -0.2}
  wiggle_left_eye_brow_a: {left_brow_inner: 0.01, left_brow_middle: 0.01, left_brow_outer: 0.01, left_upper_eyelid: 1.1,
                           left_lower_eyelid: -0.6}
  wiggle_left_eye_brow_b: {left_brow_inner: -0.006, left_brow_middle: -0.004, left_upper_eyelid: -0.2}
  wiggle_eyes_a: {right_eye_yaw: 0.3, left_eye_yaw: 0.3}
  wiggle_eyes_b: {right_eye_yaw: -0.3, left_eye_yaw: -0.3}
  wiggle_mouth_a: {jaw: 0.15, lower_lip: -0.008, upper_lip: 0.006}
  wiggle_mouth_b: {right_mouth_corner_raise: 0.009, left_mouth_corner_raise: 0.009, right_mouth_corner_stretch: 0.008,
                   left_mouth_corner_stretch: 0.008}
  wiggle_ears_a: {right_ear_pitch: 0.7, left_ear_pitch: 0.7}
  wiggle_ears_b: {right_ear_roll: 0.9, left_ear_roll: 0.9}
  # --- babbling basis sets: poses spread over each zone's joint space ------------------
  # The arms' 15 (thesis 3.2.2: about 15 poses train a 6-joint arm) are a maximin Latin
  # hypercube over shoulder pitch [0.3, 1.9], roll [0.05, 1.2], yaw [-0.4, 0.8], elbow
  # [0.45, 1.85], wrist roll [-0.8, 1.0] and wrist pitch [-0.6, 1.1] (the push uses up to
  # 1.2 rad of wrist pitch), with the forearm above the table (shoulder pitch + elbow at
  # least 1.25) and no hand across the chest; the left arm's are the right arm's mirrored.
  # The check_ poses are six more of the same design that babbling never uses: the
  # held-out poses a learned map is checked on (`held_out` below).
  babble_right_arm_1: {right_shoulder_pitch: 0.41, right_shoulder_roll: 1.18, right_shoulder_yaw: 0.55, right_elbow: 1.37, right_wrist_roll: 0.68, right_wrist_pitch: -0.33}
  babble_right_arm_2: {right_shoulder_pitch: 1.23, right_shoulder_roll: 0.71, right_shoulder_yaw: 0.46, right_elbow: 1.46, right_wrist_roll: 0.54, right_wrist_pitch: -0.38}
  babble_right_arm_3: {right_shoulder_pitch: 1.76, right_shoulder_roll: 0.39, right_shoulder_yaw: 0.38, right_elbow: 0.67, right_wrist_roll: -0.49, right_wrist_pitch: 0.01}
  babble_right_arm_4: {right_shoulder_pitch: 1.66, right_shoulder_roll: 0.87, right_shoulder_yaw: -0.39, right_elbow: 0.82, right_wrist_roll: 0.62, right_wrist_pitch: 0.35}
  babble_right_arm_5: {right_shoulder_pitch: 0.80, right_shoulder_roll: 0.58, right_shoulder_yaw: -0.16, right_elbow: 1.11, right_wrist_roll: 0.83, right_wrist_pitch: -0.08}
  babble_right_arm_6: {right_shoulder_pitch: 1.21, right_shoulder_roll: 0.82, right_shoulder_yaw: 0.11, right_elbow: 0.77, right_wrist_roll: -0.15, right_wrist_pitch: -0.21}
  babble_right_arm_7: {right_shoulder_pitch: 1.58, right_shoulder_roll: 1.10, right_shoulder_yaw: 0.16, right_elbow: 0.57, right_wrist_roll: -0.55, right_wrist_pitch: 0.44}
  babble_right_arm_8: {right_shoulder_pitch: 0.94, right_shoulder_roll: 0.23, right_shoulder_yaw: 0.59, right_elbow: 0.59, right_wrist_roll: 0.83, right_wrist_pitch: 0.80}
  babble_right_arm_9: {right_shoulder_pitch: 1.13, right_shoulder_roll: 0.77, right_shoulder_yaw: -0.17, right_elbow: 1.29, right_wrist_roll: 0.98, right_wrist_pitch: 0.66}
  babble_right_arm_10: {right_shoulder_pitch: 1.90, right_shoulder_roll: 0.14, right_shoulder_yaw: 0.03, right_elbow: 0.51, right_wrist_roll: 0.44, right_wrist_pitch: 0.14}
  babble_right_arm_11: {right_shoulder_pitch: 0.52, right_shoulder_roll: 0.53, right_shoulder_yaw: 0.76, right_elbow: 1.54, right_wrist_roll: 0.25, right_wrist_pitch: 0.24}
  babble_right_arm_12: {right_shoulder_pitch: 1.04, right_shoulder_roll: 0.73, right_shoulder_yaw: -0.11, right_elbow: 1.00, right_wrist_roll: -0.20, right_wrist_pitch: 0.47}
  babble_right_arm_13: {right_shoulder_pitch: 1.71, right_shoulder_roll: 0.96, right_shoulder_yaw: 0.49, right_elbow: 1.13, right_wrist_roll: -0.72, right_wrist_pitch: 0.74}
  babble_right_arm_14: {right_shoulder_pitch: 1.42, right_shoulder_roll: 0.44, right_shoulder_yaw: 0.18, right_elbow: 0.97, right_wrist_roll: -0.33, right_wrist_pitch: 0.92}
  babble_right_arm_15: {right_shoulder_pitch: 1.30, right_shoulder_roll: 0.27, right_shoulder_yaw: 0.27, right_elbow: 1.79, right_wrist_roll: 0.33, right_wrist_pitch: 0.05}
  babble_left_arm_1: {left_shoulder_pitch: 0.41, left_shoulder_roll: 1.18, left_shoulder_yaw: 0.55, left_elbow: 1.37, left_wrist_roll: 0.68, left_wrist_pitch: -0.33}
  babble_left_arm_2: {left_shoulder_pitch: 1.23, left_shoulder_roll: 0.71, left_shoulder_yaw: 0.46, left_elbow: 1.46, left_wrist_roll: 0.54, left_wrist_pitch: -0.38}
  babble_left_arm_3: {left_shoulder_pitch: 1.76, left_shoulder_roll: 0.39, left_shoulder_yaw: 0.38, left_elbow: 0.67, left_wrist_roll: -0.49, left_wrist_pitch: 0.01}
  babble_left_arm_4: {left_shoulder_pitch: 1.66, left_shoulder_roll: 0.87, left_shoulder_yaw: -0.39, left_elbow: 0.82, left_wrist_roll: 0.62, left_wrist_pitch: 0.35}
  babble_left_arm_5: {left_shoulder_pitch: 0.80, left_shoulder_roll: 0.58, left_shoulder_yaw: -0.16, left_elbow: 1.11, left_wrist_roll: 0.83, left_wrist_pitch: -0.08}
  babble_left_arm_6: {left_shoulder_pitch: 1.21, left_shoulder_roll: 0.82, left_shoulder_yaw: 0.11, left_elbow: 0.77, left_wrist_roll: -0.15, left_wrist_pitch: -0.21}
  babble_left_arm_7: {left_shoulder_pitch: 1.58, left_shoulder_roll: 1.10, left_shoulder_yaw: 0.16, left_elbow: 0.57, left_wrist_roll: -0.55, left_wrist_pitch: 0.44}
  babble_left_arm_8: {left_shoulder_pitch: 0.94, left_shoulder_roll: 0.23, left_shoulder_yaw: 0.59, left_elbow: 0.59, left_wrist_roll: 0.83, left_wrist_pitch: 0.80}
  babble_left_arm_9: {left_shoulder_pitch: 1.13, left_shoulder_roll: 0.77, left_shoulder_yaw: -0.17, left_elbow: 1.29, left_wrist_roll: 0.98, left_wrist_pitch: 0.66}
  babble_left_arm_10: {left_shoulder_pitch: 1.90, left_shoulder_roll: 0.14, left_shoulder_yaw: 0.03, left_elbow: 0.51, left_wrist_roll: 0.44, left_wrist_pitch: 0.14}
  babble_left_arm_11: {left_shoulder_pitch: 0.52, left_shoulder_roll: 0.53, left_shoulder_yaw: 0.76, left_elbow: 1.54, left_wrist_roll: 0.25, left_wrist_pitch: 0.24}
  babble_left_arm_12: {left_shoulder_pitch: 1.04, left_shoulder_roll: 0.73, left_shoulder_yaw: -0.11, left_elbow: 1.00, left_wrist_roll: -0.20, left_wrist_pitch: 0.47}
  babble_left_arm_13: {left_shoulder_pitch: 1.71, left_shoulder_roll: 0.96, left_shoulder_yaw: 0.49, left_elbow: 1.13, left_wrist_roll: -0.72, left_wrist_pitch: 0.74}
  babble_left_arm_14: {left_shoulder_pitch: 1.42, left_shoulder_roll: 0.44, left_shoulder_yaw: 0.18, left_elbow: 0.97, left_wrist_roll: -0.33, left_wrist_pitch: 0.92}
  babble_left_arm_15: {left_shoulder_pitch: 1.30, left_shoulder_roll: 0.27, left_shoulder_yaw: 0.27, left_elbow: 1.79, left_wrist_roll: 0.33, left_wrist_pitch: 0.05}
  check_right_arm_1: {right_shoulder_pitch: 0.76, right_shoulder_roll: 0.61, right_shoulder_yaw: -0.04, right_elbow: 1.63, right_wrist_roll: 0.07, right_wrist_pitch: 0.95}
  check_right_arm_2: {right_shoulder_pitch: 0.84, right_shoulder_roll: 0.17, right_shoulder_yaw: -0.28, right_elbow: 0.90, right_wrist_roll: 0.17, right_wrist_pitch: -0.56}
  check_right_arm_3: {right_shoulder_pitch: 0.37, right_shoulder_roll: 0.36, right_shoulder_yaw: 0.67, right_elbow: 1.76, right_wrist_roll: -0.44, right_wrist_pitch: 1.06}
  check_right_arm_4: {right_shoulder_pitch: 0.63, right_shoulder_roll: 1.04, right_shoulder_yaw: 0.71, right_elbow: 1.41, right_wrist_roll: -0.06, right_wrist_pitch: 0.55}
  check_right_arm_5: {right_shoulder_pitch: 1.48, right_shoulder_roll: 0.09, right_shoulder_yaw: -0.32, right_elbow: 1.23, right_wrist_roll: 0.05, right_wrist_pitch: -0.14}
  check_right_arm_6: {right_shoulder_pitch: 0.59, right_shoulder_roll: 1.02, right_shoulder_yaw: 0.34, right_elbow: 1.67, right_wrist_roll: -0.66, right_wrist_pitch: -0.48}
  check_left_arm_1: {left_shoulder_pitch: 0.76, left_shoulder_roll: 0.61, left_shoulder_yaw: -0.04, left_elbow: 1.63, left_wrist_roll: 0.07, left_wrist_pitch: 0.95}
  check_left_arm_2: {left_shoulder_pitch: 0.84, left_shoulder_roll: 0.17, left_shoulder_yaw: -0.28, left_elbow: 0.90, left_wrist_roll: 0.17, left_wrist_pitch: -0.56}
  check_left_arm_3: {left_shoulder_pitch: 0.37, left_shoulder_roll: 0.36, left_shoulder_yaw: 0.67, left_elbow: 1.76, left_wrist_roll: -0.44, left_wrist_pitch: 1.06}
  check_left_arm_4: {left_shoulder_pitch: 0.63, left_shoulder_roll: 1.04, left_shoulder_yaw: 0.71, left_elbow: 1.41, left_wrist_roll: -0.06, left_wrist_pitch: 0.55}
  check_left_arm_5: {left_shoulder_pitch: 1.48, left_shoulder_roll: 0.09, left_shoulder_yaw: -0.32, left_elbow: 1.23, left_wrist_roll: 0.05, left_wrist_pitch: -0.14}
  check_left_arm_6: {left_shoulder_pitch: 0.59, left_shoulder_roll: 1.02, left_shoulder_yaw: 0.34, left_elbow: 1.67, left_wrist_roll: -0.66, left_wrist_pitch: -0.48}
  # The torso's 9 (thesis: about 9 train the 2-joint torso): yaw (within +-0.24, where the
  # hips clear the table) and pitch on a 3 x 3 grid, the elbows bent up when it leans
  # forward so the hands stay above the table.
  babble_torso_1: {torso_yaw: -0.24, torso_pitch: -0.15}
  babble_torso_2: {torso_yaw: 0.0, torso_pitch: -0.15}
  babble_torso_3: {torso_yaw: 0.24, torso_pitch: -0.15}
  babble_torso_4: {torso_yaw: -0.24, torso_pitch: 0.12}
  babble_torso_5: {torso_yaw: 0.0, torso_pitch: 0.12}
  babble_torso_6: {torso_yaw: 0.24, torso_pitch: 0.12}
  babble_torso_7: {torso_yaw: -0.24, torso_pitch: 0.4, right_elbow: 1.7, left_elbow: 1.7}
  babble_torso_8: {torso_yaw: 0.0, torso_pitch: 0.4, right_elbow: 1.7, left_elbow: 1.7}
  babble_torso_9: {torso_yaw: 0.24, torso_pitch: 0.4, right_elbow: 1.7, left_elbow: 1.7}
  check_torso_1: {torso_yaw: 0.15, torso_pitch: 0.25, right_elbow: 1.7, left_elbow: 1.7}
  check_torso_2: {torso_yaw: -0.15, torso_pitch: 0.25, right_elbow: 1.7, left_elbow: 1.7}
  check_torso_3: {torso_yaw: 0.12, torso_pitch: -0.05}
  check_torso_4: {torso_yaw: -0.12, torso_pitch: -0.05}
  babble_head_1: {neck_yaw: 0.8, neck_pitch: 0.2}
  babble_head_2: {neck_yaw: -0.8, neck_pitch: -0.2}
  babble_head_3: {neck_roll: 0.3, head_pitch: 0.3}
  babble_head_4: {neck_roll: -0.3, head_pitch: -0.3}
  # The face by the thesis's three regions (3.1.3): each eye with its brow, and the mouth.
  babble_right_eye_brow_1: {right_brow_inner: 0.012, right_brow_middle: 0.008, right_upper_eyelid: 1.2}
  babble_right_eye_brow_2: {right_brow_outer: 0.012, right_brow_inner: -0.008, right_upper_eyelid_roll: 0.35,
                            right_upper_eyelid: 0.5}
  babble_right_eye_brow_3: {right_brow_middle: -0.008, right_lower_eyelid: -0.8, right_upper_eyelid: -0.25}
  babble_right_eye_brow_4: {right_brow_inner: -0.006, right_brow_outer: 0.01, right_lower_eyelid: -0.4}
  babble_left_eye_brow_1: {left_brow_inner: 0.012, left_brow_middle: 0.008, left_upper_eyelid: 1.2}
  babble_left_eye_brow_2: {left_brow_outer: 0.012, left_brow_inner: -0.008, left_upper_eyelid_roll: 0.35,
                           left_upper_eyelid: 0.5}
  babble_left_eye_brow_3: {left_brow_middle: -0.008, left_lower_eyelid: -0.8, left_upper_eyelid: -0.25}
  babble_left_eye_brow_4: {left_brow_inner: -0.006, left_brow_outer: 0.01, left_lower_eyelid: -0.4}
  babble_eyes_1: {right_eye_yaw: 0.35, left_eye_yaw: 0.35}
  babble_eyes_2: {right_eye_yaw: -0.35, left_eye_yaw: -0.35}
  babble_mouth_1: {jaw: 0.2}
  babble_mouth_2: {right_mouth_corner_raise: 0.01, left_mouth_corner_raise: 0.01, right_cheek: 0.008, left_cheek: 0.008}
  babble_mouth_3: {right_mouth_corner_raise: -0.01, left_mouth_corner_raise: -0.01, lower_lip: -0.01}
  babble_mouth_4: {right_mouth_corner_stretch: 0.01, left_mouth_corner_stretch: 0.01, upper_lip: 0.01, nose_wrinkle: 0.005}
  babble_ears_1: {right_ear_pitch: 0.9, left_ear_pitch: 0.9}
  babble_ears_2: {right_ear_pitch: -0.5, left_ear_pitch: -0.5, right_ear_roll: 1.1, left_ear_roll: 1.1}

blended:
  # The fingertip 7 cm above table point (x, y).
  push_hover:
    parameters: {x: [0.22, 0.36], y: [-0.30, -0.04]}
    base: push_hand
    examples:
      - {at: [0.220, -0.300], joints: {torso_pitch: 0.0404, right_shoulder_pitch: 0.4282, right_shoulder_roll: 0.7771, right_shoulder_yaw: 0.4179, right_elbow: 0.8918, right_wrist_roll: 0.5600, right_wrist_pitch: 1.1579}}
      - {at: [0.220, -0.235], joints: {torso_pitch: -0.0663, right_shoulder_pitch: 0.4884, right_shoulder_roll: 0.5951, right_shoulder_yaw: 0.5818, right_elbow: 0.8937, right_wrist_roll: 0.6603, right_wrist_pitch: 1.2000}}
      - {at: [0.220, -0.170], joints: {torso_pitch: -0.1362, right_shoulder_pitch: 0.5525, right_shoulder_roll: 0.3924, right_shoulder_yaw: 0.7302, right_elbow: 0.8245, right_wrist_roll: 0.7194, right_wrist_pitch: 1.2000}}
      - {at: [0.220, -0.105], joints: {torso_pitch: -0.1432, right_shoulder_pitch: 0.6130, right_shoulder_roll: 0.1791, right_shoulder_yaw: 0.8322, right_elbow: 0.7439, right_wrist_roll: 0.7789, right_wrist_pitch: 1.2000}}
      - {at: [0.220, -0.040], joints: {torso_pitch: -0.0840, right_shoulder_pitch: 0.6808, right_shoulder_roll: -0.0401, right_shoulder_yaw: 0.9095, right_elbow: 0.6693, right_wrist_roll: 0.8515, right_wrist_pitch: 1.1979}}
      - {at: [0.255, -0.300], joints: {torso_pitch: 0.1327, right_shoulder_pitch: 0.5596, right_shoulder_roll: 0.7565, right_shoulder_yaw: 0.4118, right_elbow: 0.8583, right_wrist_roll: 0.5818, right_wrist_pitch: 1.1592}}
      - {at: [0.255, -0.235], joints: {torso_pitch: 0.0327, right_shoulder_pitch: 0.6104, right_shoulder_roll: 0.5667, right_shoulder_yaw: 0.5608, right_elbow: 0.8448, right_wrist_roll: 0.6855, right_wrist_pitch: 1.1952}}
      - {at: [0.255, -0.170], joints: {torso_pitch: -0.0244, right_shoulder_pitch: 0.6642, right_shoulder_roll: 0.3671, right_shoulder_yaw: 0.6930, right_elbow: 0.7853, right_wrist_roll: 0.7526, right_wrist_pitch: 1.2000}}
      - {at: [0.255, -0.105], joints: {torso_pitch: -0.0248, right_shoulder_pitch: 0.7213, right_shoulder_roll: 0.1629, right_shoulder_yaw: 0.7952, right_elbow: 0.7208, right_wrist_roll: 0.8119, right_wrist_pitch: 1.2000}}
      - {at: [0.255, -0.040], joints: {torso_pitch: 0.0258, right_shoulder_pitch: 0.7915, right_shoulder_roll: -0.0506, right_shoulder_yaw: 0.8825, right_elbow: 0.6433, right_wrist_roll: 0.8692, right_wrist_pitch: 1.1797}}
      - {at: [0.290, -0.300], joints: {torso_pitch: 0.2241, right_shoulder_pitch: 0.6932, right_shoulder_roll: 0.7414, right_shoulder_yaw: 0.4071, right_elbow: 0.8340, right_wrist_roll: 0.6019, right_wrist_pitch: 1.1680}}
      - {at: [0.290, -0.235], joints: {torso_pitch: 0.1293, right_shoulder_pitch: 0.7350, right_shoulder_roll: 0.5476, right_shoulder_yaw: 0.5485, right_elbow: 0.8090, right_wrist_roll: 0.7017, right_wrist_pitch: 1.1900}}
      - {at: [0.290, -0.170], joints: {torso_pitch: 0.0813, right_shoulder_pitch: 0.7809, right_shoulder_roll: 0.3513, right_shoulder_yaw: 0.6698, right_elbow: 0.7582, right_wrist_roll: 0.7714, right_wrist_pitch: 1.1968}}
      - {at: [0.290, -0.105], joints: {torso_pitch: 0.0817, right_shoulder_pitch: 0.8360, right_shoulder_roll: 0.1510, right_shoulder_yaw: 0.7720, right_elbow: 0.6968, right_wrist_roll: 0.8271, right_wrist_pitch: 1.1906}}
      - {at: [0.290, -0.040], joints: {torso_pitch: 0.1310, right_shoulder_pitch: 0.9071, right_shoulder_roll: -0.0574, right_shoulder_yaw: 0.8594, right_elbow: 0.6282, right_wrist_roll: 0.8808, right_wrist_pitch: 1.1747}}
      - {at: [0.325, -0.300], joints: {torso_pitch: 0.3136, right_shoulder_pitch: 0.8317, right_shoulder_roll: 0.7287, right_shoulder_yaw: 0.4047, right_elbow: 0.8125, right_wrist_roll: 0.6222, right_wrist_pitch: 1.1828}}
      - {at: [0.325, -0.235], joints: {torso_pitch: 0.2244, right_shoulder_pitch: 0.8635, right_shoulder_roll: 0.5331, right_shoulder_yaw: 0.5385, right_elbow: 0.7821, right_wrist_roll: 0.7162, right_wrist_pitch: 1.1937}}
      - {at: [0.325, -0.170], joints: {torso_pitch: 0.1813, right_shoulder_pitch: 0.9031, right_shoulder_roll: 0.3389, right_shoulder_yaw: 0.6539, right_elbow: 0.7343, right_wrist_roll: 0.7832, right_wrist_pitch: 1.1955}}
      - {at: [0.325, -0.105], joints: {torso_pitch: 0.1838, right_shoulder_pitch: 0.9558, right_shoulder_roll: 0.1420, right_shoulder_yaw: 0.7526, right_elbow: 0.6790, right_wrist_roll: 0.8372, right_wrist_pitch: 1.1900}}
      - {at: [0.325, -0.040], joints: {torso_pitch: 0.2321, right_shoulder_pitch: 1.0281, right_shoulder_roll: -0.0626, right_shoulder_yaw: 0.8384, right_elbow: 0.6182, right_wrist_roll: 0.8880, right_wrist_pitch: 1.1796}}
      - {at: [0.360, -0.300], joints: {torso_pitch: 0.4008, right_shoulder_pitch: 0.9774, right_shoulder_roll: 0.7157, right_shoulder_yaw: 0.4056, right_elbow: 0.7881, right_wrist_roll: 0.6434, right_wrist_pitch: 1.2000}}
      - {at: [0.360, -0.235], joints: {torso_pitch: 0.3164, right_shoulder_pitch: 0.9980, right_shoulder_roll: 0.5200, right_shoulder_yaw: 0.5327, right_elbow: 0.7550, right_wrist_roll: 0.7286, right_wrist_pitch: 1.2000}}
      - {at: [0.360, -0.170], joints: {torso_pitch: 0.2779, right_shoulder_pitch: 1.0310, right_shoulder_roll: 0.3282, right_shoulder_yaw: 0.6412, right_elbow: 0.7124, right_wrist_roll: 0.7922, right_wrist_pitch: 1.2000}}
      - {at: [0.360, -0.105], joints: {torso_pitch: 0.2827, right_shoulder_pitch: 1.0815, right_shoulder_roll: 0.1344, right_shoulder_yaw: 0.7354, right_elbow: 0.6645, right_wrist_roll: 0.8444, right_wrist_pitch: 1.1976}}
      - {at: [0.360, -0.040], joints: {torso_pitch: 0.3301, right_shoulder_pitch: 1.1552, right_shoulder_roll: -0.0674, right_shoulder_yaw: 0.8183, right_elbow: 0.6092, right_wrist_roll: 0.8916, right_wrist_pitch: 1.1913}}
  # The fingertip at z = 0.021: 9 mm into a button whose cap top is at z = 0.03.
  push_press:
    parameters: {x: [0.22, 0.36], y: [-0.30, -0.04]}
    base: push_hand
    examples:
      - {at: [0.220, -0.300], joints: {torso_pitch: 0.1675, right_shoulder_pitch: 0.3797, right_shoulder_roll: 0.7092, right_shoulder_yaw: 0.3606, right_elbow: 0.7912, right_wrist_roll: 0.5460, right_wrist_pitch: 0.9575}}
      - {at: [0.220, -0.235], joints: {torso_pitch: 0.0603, right_shoulder_pitch: 0.4288, right_shoulder_roll: 0.5405, right_shoulder_yaw: 0.5184, right_elbow: 0.8019, right_wrist_roll: 0.6835, right_wrist_pitch: 1.0024}}
      - {at: [0.220, -0.170], joints: {torso_pitch: -0.0027, right_shoulder_pitch: 0.4885, right_shoulder_roll: 0.3507, right_shoulder_yaw: 0.6595, right_elbow: 0.7515, right_wrist_roll: 0.7823, right_wrist_pitch: 1.0259}}
      - {at: [0.220, -0.105], joints: {torso_pitch: -0.0102, right_shoulder_pitch: 0.5537, right_shoulder_roll: 0.1477, right_shoulder_yaw: 0.7771, right_elbow: 0.6717, right_wrist_roll: 0.8593, right_wrist_pitch: 1.0228}}
      - {at: [0.220, -0.040], joints: {torso_pitch: 0.0438, right_shoulder_pitch: 0.6290, right_shoulder_roll: -0.0659, right_shoulder_yaw: 0.8762, right_elbow: 0.5801, right_wrist_roll: 0.9336, right_wrist_pitch: 0.9978}}
      - {at: [0.255, -0.300], joints: {torso_pitch: 0.2539, right_shoulder_pitch: 0.5099, right_shoulder_roll: 0.7024, right_shoulder_yaw: 0.3594, right_elbow: 0.7797, right_wrist_roll: 0.5648, right_wrist_pitch: 0.9756}}
      - {at: [0.255, -0.235], joints: {torso_pitch: 0.1528, right_shoulder_pitch: 0.5541, right_shoulder_roll: 0.5253, right_shoulder_yaw: 0.5084, right_elbow: 0.7730, right_wrist_roll: 0.6963, right_wrist_pitch: 1.0050}}
      - {at: [0.255, -0.170], joints: {torso_pitch: 0.0975, right_shoulder_pitch: 0.6074, right_shoulder_roll: 0.3361, right_shoulder_yaw: 0.6414, right_elbow: 0.7223, right_wrist_roll: 0.7927, right_wrist_pitch: 1.0187}}
      - {at: [0.255, -0.105], joints: {torso_pitch: 0.0948, right_shoulder_pitch: 0.6690, right_shoulder_roll: 0.1382, right_shoulder_yaw: 0.7555, right_elbow: 0.6527, right_wrist_roll: 0.8695, right_wrist_pitch: 1.0155}}
      - {at: [0.255, -0.040], joints: {torso_pitch: 0.1479, right_shoulder_pitch: 0.7440, right_shoulder_roll: -0.0688, right_shoulder_yaw: 0.8558, right_elbow: 0.5763, right_wrist_roll: 0.9420, right_wrist_pitch: 1.0004}}
      - {at: [0.290, -0.300], joints: {torso_pitch: 0.3390, right_shoulder_pitch: 0.6422, right_shoulder_roll: 0.6987, right_shoulder_yaw: 0.3591, right_elbow: 0.7746, right_wrist_roll: 0.5841, right_wrist_pitch: 1.0007}}
      - {at: [0.290, -0.235], joints: {torso_pitch: 0.2440, right_shoulder_pitch: 0.6805, right_shoulder_roll: 0.5158, right_shoulder_yaw: 0.5005, right_elbow: 0.7564, right_wrist_roll: 0.7088, right_wrist_pitch: 1.0176}}
      - {at: [0.290, -0.170], joints: {torso_pitch: 0.1947, right_shoulder_pitch: 0.7282, right_shoulder_roll: 0.3270, right_shoulder_yaw: 0.6270, right_elbow: 0.7068, right_wrist_roll: 0.8019, right_wrist_pitch: 1.0243}}
      - {at: [0.290, -0.105], joints: {torso_pitch: 0.1947, right_shoulder_pitch: 0.7871, right_shoulder_roll: 0.1325, right_shoulder_yaw: 0.7381, right_elbow: 0.6446, right_wrist_roll: 0.8770, right_wrist_pitch: 1.0217}}
      - {at: [0.290, -0.040], joints: {torso_pitch: 0.2459, right_shoulder_pitch: 0.8625, right_shoulder_roll: -0.0703, right_shoulder_yaw: 0.8378, right_elbow: 0.5781, right_wrist_roll: 0.9467, right_wrist_pitch: 1.0141}}
      - {at: [0.325, -0.300], joints: {torso_pitch: 0.4224, right_shoulder_pitch: 0.7796, right_shoulder_roll: 0.6958, right_shoulder_yaw: 0.3604, right_elbow: 0.7702, right_wrist_roll: 0.6043, right_wrist_pitch: 1.0307}}
      - {at: [0.325, -0.235], joints: {torso_pitch: 0.3329, right_shoulder_pitch: 0.8104, right_shoulder_roll: 0.5089, right_shoulder_yaw: 0.4947, right_elbow: 0.7452, right_wrist_roll: 0.7212, right_wrist_pitch: 1.0376}}
      - {at: [0.325, -0.170], joints: {torso_pitch: 0.2884, right_shoulder_pitch: 0.8527, right_shoulder_roll: 0.3207, right_shoulder_yaw: 0.6155, right_elbow: 0.6974, right_wrist_roll: 0.8100, right_wrist_pitch: 1.0394}}
      - {at: [0.325, -0.105], joints: {torso_pitch: 0.2903, right_shoulder_pitch: 0.9093, right_shoulder_roll: 0.1285, right_shoulder_yaw: 0.7232, right_elbow: 0.6409, right_wrist_roll: 0.8824, right_wrist_pitch: 1.0374}}
      - {at: [0.325, -0.040], joints: {torso_pitch: 0.3395, right_shoulder_pitch: 0.9855, right_shoulder_roll: -0.0715, right_shoulder_yaw: 0.8208, right_elbow: 0.5811, right_wrist_roll: 0.9482, right_wrist_pitch: 1.0351}}
      - {at: [0.360, -0.300], joints: {torso_pitch: 0.5000, right_shoulder_pitch: 0.9257, right_shoulder_roll: 0.6895, right_shoulder_yaw: 0.3650, right_elbow: 0.7565, right_wrist_roll: 0.6263, right_wrist_pitch: 1.0612}}
      - {at: [0.360, -0.235], joints: {torso_pitch: 0.4199, right_shoulder_pitch: 0.9456, right_shoulder_roll: 0.5027, right_shoulder_yaw: 0.4911, right_elbow: 0.7341, right_wrist_roll: 0.7337, right_wrist_pitch: 1.0627}}
      - {at: [0.360, -0.170], joints: {torso_pitch: 0.3795, right_shoulder_pitch: 0.9822, right_shoulder_roll: 0.3151, right_shoulder_yaw: 0.6062, right_elbow: 0.6894, right_wrist_roll: 0.8171, right_wrist_pitch: 1.0609}}
      - {at: [0.360, -0.105], joints: {torso_pitch: 0.3827, right_shoulder_pitch: 1.0366, right_shoulder_roll: 0.1248, right_shoulder_yaw: 0.7099, right_elbow: 0.6376, right_wrist_roll: 0.8857, right_wrist_pitch: 1.0594}}
      - {at: [0.360, -0.040], joints: {torso_pitch: 0.4303, right_shoulder_pitch: 1.1140, right_shoulder_roll: -0.0734, right_shoulder_yaw: 0.8042, right_elbow: 0.5825, right_wrist_roll: 0.9470, right_wrist_pitch: 1.0607}}

  # The open movement's poses take the door panel's top-face centre (x, y): the fingertip
  # 3.15 cm behind it (toward -y: the 4 cm panel's back face, the finger's 7.5 mm radius and
  # 4 mm to spare), 7 cm above the table.
  open_hover:
    parameters: {x: [0.22, 0.32], y: [-0.265, -0.105]}
    base: push_hand
    examples:
      - {at: [0.220, -0.265], joints: {torso_pitch: 0.0333, right_shoulder_pitch: 0.4313, right_shoulder_roll: 0.7676, right_shoulder_yaw: 0.4266, right_elbow: 0.8931, right_wrist_roll: 0.5659, right_wrist_pitch: 1.1610}}
      - {at: [0.220, -0.210], joints: {torso_pitch: -0.0585, right_shoulder_pitch: 0.4811, right_shoulder_roll: 0.6143, right_shoulder_yaw: 0.5660, right_elbow: 0.8969, right_wrist_roll: 0.6518, right_wrist_pitch: 1.1989}}
      - {at: [0.220, -0.160], joints: {torso_pitch: -0.1250, right_shoulder_pitch: 0.5262, right_shoulder_roll: 0.4623, right_shoulder_yaw: 0.6874, right_elbow: 0.8523, right_wrist_roll: 0.7010, right_wrist_pitch: 1.1999}}
      - {at: [0.220, -0.105], joints: {torso_pitch: -0.1551, right_shoulder_pitch: 0.5782, right_shoulder_roll: 0.2847, right_shoulder_yaw: 0.7897, right_elbow: 0.7819, right_wrist_roll: 0.7469, right_wrist_pitch: 1.1999}}
      - {at: [0.270, -0.265], joints: {torso_pitch: 0.1654, right_shoulder_pitch: 0.6191, right_shoulder_roll: 0.7393, right_shoulder_yaw: 0.4178, right_elbow: 0.8466, right_wrist_roll: 0.5964, right_wrist_pitch: 1.1640}}
      - {at: [0.270, -0.210], joints: {torso_pitch: 0.0819, right_shoulder_pitch: 0.6588, right_shoulder_roll: 0.5769, right_shoulder_yaw: 0.5407, right_elbow: 0.8311, right_wrist_roll: 0.6841, right_wrist_pitch: 1.1903}}
      - {at: [0.270, -0.160], joints: {torso_pitch: 0.0330, right_shoulder_pitch: 0.6963, right_shoulder_roll: 0.4253, right_shoulder_yaw: 0.6421, right_elbow: 0.7927, right_wrist_roll: 0.7421, right_wrist_pitch: 1.1987}}
      - {at: [0.270, -0.105], joints: {torso_pitch: 0.0151, right_shoulder_pitch: 0.7410, right_shoulder_roll: 0.2560, right_shoulder_yaw: 0.7365, right_elbow: 0.7413, right_wrist_roll: 0.7926, right_wrist_pitch: 1.1993}}
      - {at: [0.320, -0.265], joints: {torso_pitch: 0.2950, right_shoulder_pitch: 0.8132, right_shoulder_roll: 0.7201, right_shoulder_yaw: 0.4124, right_elbow: 0.8148, right_wrist_roll: 0.6247, right_wrist_pitch: 1.1814}}
      - {at: [0.320, -0.210], joints: {torso_pitch: 0.2180, right_shoulder_pitch: 0.8413, right_shoulder_roll: 0.5546, right_shoulder_yaw: 0.5269, right_elbow: 0.7900, right_wrist_roll: 0.7058, right_wrist_pitch: 1.1922}}
      - {at: [0.320, -0.160], joints: {torso_pitch: 0.1766, right_shoulder_pitch: 0.8709, right_shoulder_roll: 0.4049, right_shoulder_yaw: 0.6197, right_elbow: 0.7549, right_wrist_roll: 0.7618, right_wrist_pitch: 1.1956}}
      - {at: [0.320, -0.105], joints: {torso_pitch: 0.1626, right_shoulder_pitch: 0.9107, right_shoulder_roll: 0.2395, right_shoulder_yaw: 0.7090, right_elbow: 0.7093, right_wrist_roll: 0.8103, right_wrist_pitch: 1.1930}}
  # ... down beside the panel's back face, at z = 0.021 (the panel is 5 cm high).
  open_touch:
    parameters: {x: [0.22, 0.32], y: [-0.265, -0.105]}
    base: push_hand
    examples:
      - {at: [0.220, -0.265], joints: {torso_pitch: 0.1603, right_shoulder_pitch: 0.3821, right_shoulder_roll: 0.7005, right_shoulder_yaw: 0.3692, right_elbow: 0.7927, right_wrist_roll: 0.5538, right_wrist_pitch: 0.9603}}
      - {at: [0.220, -0.210], joints: {torso_pitch: 0.0689, right_shoulder_pitch: 0.4234, right_shoulder_roll: 0.5583, right_shoulder_yaw: 0.5031, right_elbow: 0.8034, right_wrist_roll: 0.6712, right_wrist_pitch: 0.9987}}
      - {at: [0.220, -0.160], joints: {torso_pitch: 0.0124, right_shoulder_pitch: 0.4679, right_shoulder_roll: 0.4155, right_shoulder_yaw: 0.6154, right_elbow: 0.7735, right_wrist_roll: 0.7534, right_wrist_pitch: 1.0211}}
      - {at: [0.220, -0.105], joints: {torso_pitch: -0.0142, right_shoulder_pitch: 0.5213, right_shoulder_roll: 0.2474, right_shoulder_yaw: 0.7229, right_elbow: 0.7124, right_wrist_roll: 0.8231, right_wrist_pitch: 1.0274}}
      - {at: [0.270, -0.265], joints: {torso_pitch: 0.2839, right_shoulder_pitch: 0.5684, right_shoulder_roll: 0.6910, right_shoulder_yaw: 0.3673, right_elbow: 0.7770, right_wrist_roll: 0.5804, right_wrist_pitch: 0.9871}}
      - {at: [0.270, -0.210], joints: {torso_pitch: 0.1997, right_shoulder_pitch: 0.6036, right_shoulder_roll: 0.5389, right_shoulder_yaw: 0.4906, right_elbow: 0.7672, right_wrist_roll: 0.6899, right_wrist_pitch: 1.0073}}
      - {at: [0.270, -0.160], joints: {torso_pitch: 0.1513, right_shoulder_pitch: 0.6410, right_shoulder_roll: 0.3949, right_shoulder_yaw: 0.5936, right_elbow: 0.7336, right_wrist_roll: 0.7685, right_wrist_pitch: 1.0176}}
      - {at: [0.270, -0.105], joints: {torso_pitch: 0.1320, right_shoulder_pitch: 0.6884, right_shoulder_roll: 0.2312, right_shoulder_yaw: 0.6946, right_elbow: 0.6807, right_wrist_roll: 0.8370, right_wrist_pitch: 1.0191}}
      - {at: [0.320, -0.265], joints: {torso_pitch: 0.4048, right_shoulder_pitch: 0.7610, right_shoulder_roll: 0.6865, right_shoulder_yaw: 0.3675, right_elbow: 0.7709, right_wrist_roll: 0.6080, right_wrist_pitch: 1.0271}}
      - {at: [0.320, -0.210], joints: {torso_pitch: 0.3274, right_shoulder_pitch: 0.7879, right_shoulder_roll: 0.5286, right_shoulder_yaw: 0.4824, right_elbow: 0.7505, right_wrist_roll: 0.7088, right_wrist_pitch: 1.0340}}
      - {at: [0.320, -0.160], joints: {torso_pitch: 0.2850, right_shoulder_pitch: 0.8190, right_shoulder_roll: 0.3841, right_shoulder_yaw: 0.5784, right_elbow: 0.7163, right_wrist_roll: 0.7821, right_wrist_pitch: 1.0367}}
      - {at: [0.320, -0.105], joints: {torso_pitch: 0.2701, right_shoulder_pitch: 0.8619, right_shoulder_roll: 0.2230, right_shoulder_yaw: 0.6743, right_elbow: 0.6696, right_wrist_roll: 0.8476, right_wrist_pitch: 1.0359}}
  # ... 10 cm further toward +y: the panel slid 9.6 cm.
  open_slid:
    parameters: {x: [0.22, 0.32], y: [-0.265, -0.105]}
    base: push_hand
    examples:
      - {at: [0.220, -0.265], joints: {torso_pitch: 0.0168, right_shoulder_pitch: 0.4632, right_shoulder_roll: 0.4303, right_shoulder_yaw: 0.6047, right_elbow: 0.7781, right_wrist_roll: 0.7463, right_wrist_pitch: 1.0196}}
      - {at: [0.220, -0.210], joints: {torso_pitch: -0.0135, right_shoulder_pitch: 0.5163, right_shoulder_roll: 0.2630, right_shoulder_yaw: 0.7138, right_elbow: 0.7185, right_wrist_roll: 0.8172, right_wrist_pitch: 1.0277}}
      - {at: [0.220, -0.160], joints: {torso_pitch: -0.0043, right_shoulder_pitch: 0.5683, right_shoulder_roll: 0.1041, right_shoulder_yaw: 0.7988, right_elbow: 0.6533, right_wrist_roll: 0.8746, right_wrist_pitch: 1.0193}}
      - {at: [0.220, -0.105], joints: {torso_pitch: 0.0496, right_shoulder_pitch: 0.6296, right_shoulder_roll: -0.0729, right_shoulder_yaw: 0.8757, right_elbow: 0.5823, right_wrist_roll: 0.9327, right_wrist_pitch: 0.9941}}
      - {at: [0.270, -0.265], joints: {torso_pitch: 0.1548, right_shoulder_pitch: 0.6370, right_shoulder_roll: 0.4095, right_shoulder_yaw: 0.5838, right_elbow: 0.7378, right_wrist_roll: 0.7615, right_wrist_pitch: 1.0170}}
      - {at: [0.270, -0.210], joints: {torso_pitch: 0.1322, right_shoulder_pitch: 0.6838, right_shoulder_roll: 0.2463, right_shoulder_yaw: 0.6859, right_elbow: 0.6858, right_wrist_roll: 0.8312, right_wrist_pitch: 1.0194}}
      - {at: [0.270, -0.160], joints: {torso_pitch: 0.1446, right_shoulder_pitch: 0.7334, right_shoulder_roll: 0.0935, right_shoulder_yaw: 0.7691, right_elbow: 0.6337, right_wrist_roll: 0.8880, right_wrist_pitch: 1.0148}}
      - {at: [0.270, -0.105], joints: {torso_pitch: 0.1955, right_shoulder_pitch: 0.7950, right_shoulder_roll: -0.0765, right_shoulder_yaw: 0.8473, right_elbow: 0.5791, right_wrist_roll: 0.9433, right_wrist_pitch: 1.0020}}
      - {at: [0.320, -0.265], joints: {torso_pitch: 0.2880, right_shoulder_pitch: 0.8156, right_shoulder_roll: 0.3986, right_shoulder_yaw: 0.5692, right_elbow: 0.7202, right_wrist_roll: 0.7755, right_wrist_pitch: 1.0365}}
      - {at: [0.320, -0.210], joints: {torso_pitch: 0.2701, right_shoulder_pitch: 0.8576, right_shoulder_roll: 0.2378, right_shoulder_yaw: 0.6659, right_elbow: 0.6740, right_wrist_roll: 0.8420, right_wrist_pitch: 1.0361}}
      - {at: [0.320, -0.160], joints: {torso_pitch: 0.2833, right_shoulder_pitch: 0.9058, right_shoulder_roll: 0.0882, right_shoulder_yaw: 0.7464, right_elbow: 0.6292, right_wrist_roll: 0.8959, right_wrist_pitch: 1.0345}}
      - {at: [0.320, -0.105], joints: {torso_pitch: 0.3308, right_shoulder_pitch: 0.9685, right_shoulder_roll: -0.0784, right_shoulder_yaw: 0.8227, right_elbow: 0.5834, right_wrist_roll: 0.9469, right_wrist_pitch: 1.0291}}
  # ... and lifted to 7 cm again.
  open_lift:
    parameters: {x: [0.22, 0.32], y: [-0.265, -0.105]}
    base: push_hand
    examples:
      - {at: [0.220, -0.265], joints: {torso_pitch: -0.1198, right_shoulder_pitch: 0.5213, right_shoulder_roll: 0.4781, right_shoulder_yaw: 0.6762, right_elbow: 0.8584, right_wrist_roll: 0.6969, right_wrist_pitch: 1.1999}}
      - {at: [0.220, -0.210], joints: {torso_pitch: -0.1545, right_shoulder_pitch: 0.5735, right_shoulder_roll: 0.3011, right_shoulder_yaw: 0.7820, right_elbow: 0.7882, right_wrist_roll: 0.7424, right_wrist_pitch: 1.1999}}
      - {at: [0.220, -0.160], joints: {torso_pitch: -0.1413, right_shoulder_pitch: 0.6221, right_shoulder_roll: 0.1354, right_shoulder_yaw: 0.8506, right_elbow: 0.7281, right_wrist_roll: 0.7924, right_wrist_pitch: 1.1999}}
      - {at: [0.220, -0.105], joints: {torso_pitch: -0.0786, right_shoulder_pitch: 0.6813, right_shoulder_roll: -0.0474, right_shoulder_yaw: 0.9088, right_elbow: 0.6714, right_wrist_roll: 0.8505, right_wrist_pitch: 1.1938}}
      - {at: [0.270, -0.265], joints: {torso_pitch: 0.0366, right_shoulder_pitch: 0.6924, right_shoulder_roll: 0.4406, right_shoulder_yaw: 0.6326, right_elbow: 0.7973, right_wrist_roll: 0.7371, right_wrist_pitch: 1.1983}}
      - {at: [0.270, -0.210], joints: {torso_pitch: 0.0151, right_shoulder_pitch: 0.7367, right_shoulder_roll: 0.2715, right_shoulder_yaw: 0.7286, right_elbow: 0.7459, right_wrist_roll: 0.7881, right_wrist_pitch: 1.1994}}
      - {at: [0.270, -0.160], joints: {torso_pitch: 0.0281, right_shoulder_pitch: 0.7830, right_shoulder_roll: 0.1142, right_shoulder_yaw: 0.8030, right_elbow: 0.6959, right_wrist_roll: 0.8316, right_wrist_pitch: 1.1935}}
      - {at: [0.270, -0.105], joints: {torso_pitch: 0.0762, right_shoulder_pitch: 0.8410, right_shoulder_roll: -0.0610, right_shoulder_yaw: 0.8714, right_elbow: 0.6384, right_wrist_roll: 0.8736, right_wrist_pitch: 1.1727}}
      - {at: [0.320, -0.265], joints: {torso_pitch: 0.1795, right_shoulder_pitch: 0.8677, right_shoulder_roll: 0.4199, right_shoulder_yaw: 0.6109, right_elbow: 0.7588, right_wrist_roll: 0.7570, right_wrist_pitch: 1.1954}}
      - {at: [0.320, -0.210], joints: {torso_pitch: 0.1625, right_shoulder_pitch: 0.9067, right_shoulder_roll: 0.2547, right_shoulder_yaw: 0.7013, right_elbow: 0.7136, right_wrist_roll: 0.8061, right_wrist_pitch: 1.1935}}
      - {at: [0.320, -0.160], joints: {torso_pitch: 0.1757, right_shoulder_pitch: 0.9517, right_shoulder_roll: 0.1013, right_shoulder_yaw: 0.7742, right_elbow: 0.6689, right_wrist_roll: 0.8466, right_wrist_pitch: 1.1877}}
      - {at: [0.320, -0.105], joints: {torso_pitch: 0.2222, right_shoulder_pitch: 1.0113, right_shoulder_roll: -0.0691, right_shoulder_yaw: 0.8407, right_elbow: 0.6221, right_wrist_roll: 0.8858, right_wrist_pitch: 1.1754}}

babbling:
  right_arm: [babble_right_arm_1, babble_right_arm_2, babble_right_arm_3, babble_right_arm_4, babble_right_arm_5,
              babble_right_arm_6, babble_right_arm_7, babble_right_arm_8, babble_right_arm_9, babble_right_arm_10,
              babble_right_arm_11, babble_right_arm_12, babble_right_arm_13, babble_right_arm_14, babble_right_arm_15]
  left_arm: [babble_left_arm_1, babble_left_arm_2, babble_left_arm_3, babble_left_arm_4, babble_left_arm_5,
             babble_left_arm_6, babble_left_arm_7, babble_left_arm_8, babble_left_arm_9, babble_left_arm_10,
             babble_left_arm_11, babble_left_arm_12, babble_left_arm_13, babble_left_arm_14, babble_left_arm_15]
  torso: [babble_torso_1, babble_torso_2, babble_torso_3, babble_torso_4, babble_torso_5, babble_torso_6, babble_torso_7,
          babble_torso_8, babble_torso_9]
  head: [babble_head_1, babble_head_2, babble_head_3, babble_head_4]
  right_eye_brow: [babble_right_eye_brow_1, babble_right_eye_brow_2, babble_right_eye_brow_3, babble_right_eye_brow_4]
  left_eye_brow: [babble_left_eye_brow_1, babble_left_eye_brow_2, babble_left_eye_brow_3, babble_left_eye_brow_4]
  eyes: [babble_eyes_1, babble_eyes_2]
  mouth: [babble_mouth_1, babble_mouth_2, babble_mouth_3, babble_mouth_4]
  ears: [babble_ears_1, babble_ears_2]

held_out:
  right_arm: [check_right_arm_1, check_right_arm_2, check_right_arm_3, check_right_arm_4, check_right_arm_5,
              check_right_arm_6]
  left_arm: [check_left_arm_1, check_left_arm_2, check_left_arm_3, check_left_arm_4, check_left_arm_5,
             check_left_arm_6]
  torso: [check_torso_1, check_torso_2, check_torso_3, check_torso_4]

movements:
  push:
    zone: right_arm
    doc: Press the table point (x, y) with the right index fingertip (a button's top), then lift off.
    contacts: [right_index_finger_distal, right_index_finger]
    path:
      - {pose: push_hand, duration: 0.4}
      - {pose: push_hover, duration: 1.2}
      - {pose: push_press, duration: 0.6, hold: 0.3}
      - {pose: push_hover, duration: 0.5}
      - {pose: rest, duration: 1.2}
  open:
    zone: right_arm
    doc: Slide open a door panel (4 cm wide, 5 cm high) whose top-face centre is at table point (x, y) by pushing its back face 10 cm toward +y with the right index fingertip, then lift off.
    contacts: [right_index_finger_distal, right_index_finger]
    path:
      - {pose: push_hand, duration: 0.4}
      - {pose: open_hover, duration: 1.2}
      - {pose: open_touch, duration: 0.6}
      - {pose: open_slid, duration: 1.0}
      - {pose: open_lift, duration: 0.5}
      - {pose: rest, duration: 1.2}
  point:
    zone: right_arm
    doc: Point ahead, across the table, with the right index finger.
    path:
      - {pose: push_hand, duration: 0.4}
      - {pose: point_right, duration: 1.0, hold: 1.0}
      - {pose: rest, duration: 1.0}
  wave:
    zone: right_arm
    doc: Raise the right hand and wave it three times.
    path:
      - {pose: wave_up, duration: 1.0}
      - {pose: wave_out, duration: 0.4, interpolation: smooth}
      - {pose: wave_in, duration: 0.4, interpolation: smooth}
      - {pose: wave_out, duration: 0.4, interpolation: smooth}
      - {pose: wave_in, duration: 0.4, interpolation: smooth}
      - {pose: wave_out, duration: 0.4, interpolation: smooth}
      - {pose: wave_up, duration: 0.3}
      - {pose: rest, duration: 1.0}
  reach:
    zone: arms
    doc: Lean forward and reach both arms toward the person, palms up.
    path:
      - {pose: reach_out, duration: 1.2, hold: 0.8}
      - {pose: rest, duration: 1.2}
  nod:
    zone: head
    doc: Nod twice.
    path:
      - {pose: nod_down, duration: 0.35}
      - {pose: nod_up, duration: 0.35}
      - {pose: nod_down, duration: 0.35}
      - {pose: rest, duration: 0.4}
  shrug:
    zone: arms
    doc: Shrug, palms up, head tilted, brows raised.
    path:
      - {pose: shrug_up, duration: 0.8, hold: 0.6}
      - {pose: rest, duration: 0.8}
  wiggle_right_arm: {zone: right_arm, doc: Wiggle the right arm., path: [wiggle_right_arm_a, wiggle_right_arm_b, wiggle_right_arm_a, rest]}
  wiggle_left_arm: {zone: left_arm, doc: Wiggle the left arm., path: [wiggle_left_arm_a, wiggle_left_arm_b, wiggle_left_arm_a, rest]}
  wiggle_torso: {zone: torso, doc: Wiggle the torso., path: [wiggle_torso_a, wiggle_torso_b, wiggle_torso_a, rest]}
  wiggle_head: {zone: head, doc: Wiggle the head., path: [wiggle_head_a, wiggle_head_b, wiggle_head_a, rest]}
  wiggle_right_eye_brow: {zone: right_eye_brow, doc: Wiggle the right eye's lids and brow.,
                          path: [wiggle_right_eye_brow_a, wiggle_right_eye_brow_b, wiggle_right_eye_brow_a, rest]}
  wiggle_left_eye_brow: {zone: left_eye_brow, doc: Wiggle the left eye's lids and brow.,
                         path: [wiggle_left_eye_brow_a, wiggle_left_eye_brow_b, wiggle_left_eye_brow_a, rest]}
  wiggle_eyes: {zone: eyes, doc: Wiggle the eyes., path: [wiggle_eyes_a, wiggle_eyes_b, wiggle_eyes_a, rest]}
  wiggle_mouth: {zone: mouth, doc: Wiggle the mouth., path: [wiggle_mouth_a, wiggle_mouth_b, wiggle_mouth_a, rest]}
  wiggle_ears: {zone: ears, doc: Wiggle the ears., path: [wiggle_ears_a, wiggle_ears_b, wiggle_ears_a, rest]}
