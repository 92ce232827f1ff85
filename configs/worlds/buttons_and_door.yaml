# The button task of worlds/buttons.yaml with a sliding door beside the buttons, for the
# button demonstration's door trial (configs/button_demo.yaml): everything of buttons.yaml
# (the format is documented there and in plugins/virtual_world/README.md), plus the door.
#   - {name: world, type: world.virtual, params: {file: worlds/buttons_and_door.yaml}}
#
# Doors (the part of the format buttons.yaml does not use):
#   doors: a list of
#       {id: NAME, color: NAME, position: [x, y, z], size: [x, y, z], direction: [0, 1, 0],
#        travel: 0.12, open_at: 0.06, margin: 0.01, offset: 0.0}
#       id, color, position and size are required, the rest default to the values shown.
#       A door is an upright panel, a box of size along the world's axes; position is the
#       centre of its base when closed, which stands on the table top. It slides along
#       direction (horizontal, made unit; for now along x or y) when pushed: from its back
#       (the face toward -direction) open, from its front back toward closed, between 0
#       and travel; it is open once it has slid open_at (0 < open_at <= travel). offset is
#       its slide at the start. Over its whole travel it must stay on the table within its
#       edges and out of buttons, other doors and human parts. Ids are unique among
#       buttons and doors.
description: text
#   table: {position: [x, y, z], size: [x, y, z], margin: 0.01}
#       an axis-aligned box; position is its centre, its top face is the table top.
#   buttons: a list of
#       {id: NAME, color: NAME, position: [x, y, z], radius: 0.025, height: 0.03,
#        cap_height: 0.012, travel: 0.010, press_depth: 0.006, release_depth: 0.003,
#        margin: 0.01, on: false, locks: ID, locked_by: ID}
#       id, color and position are required, the rest default to the values shown.
#       position is the centre of the button's base, which stands on the table top;
#       height is the cap's top at rest above the base. Pushing the cap down by
#       press_depth toggles the button; it is re-armed once the cap is back above
#       release_depth. locks / locked_by (either side is enough): while the lock is on,
#       the locked button does not move. Ids are letters, digits and underscores.
#   human: a list of parts, each {name: NAME, shape: box|cylinder|sphere, margin: 0.05}
#       with, for a box, size: [x, y, z]; for a cylinder, radius and either length
#       (along its z axis) or from: [x, y, z] and to: [x, y, z] (the ends of its axis);
#       for a sphere, radius; and, unless from/to are given, position: [x, y, z] (the
#       shape's centre) and rpy: [roll, pitch, yaw] (URDF's convention, default 0).
#       The world.virtual world view takes the part named hand as the human's hand and
#       the upper end of upper_arm as the human's shoulder.
#   robot: {initial: {JOINT: position, ...}}
#       the robot's joints at the start; the others are at the model's neutral
#       configuration.
# margin is the collision guard's safety distance for the object. Objects may touch but
# not reach more than 1 mm into each other (human parts are not checked against each
# other: they meet at the wrist and the elbow), and every button must stand on the
# table; world.virtual refuses the file otherwise, naming both objects.
description: Leo's table with the green, blue and red buttons and a sliding door; the human across the table

table: {position: [0.50, 0.0, -0.02], size: [0.80, 1.20, 0.04], margin: 0.01}

buttons:
  - {id: green, color: green, position: [0.36, -0.30, 0.0]}
  - {id: blue, color: blue, position: [0.34, -0.17, 0.0], locked_by: red}
  - {id: red, color: red, position: [0.27, -0.06, 0.0], locks: blue, on: true}

# A small sliding door (a cabinet's) between green and red, closed; pushed 6 cm toward +y
# it is open. Leo's open movement (configs/robots/leo/posegraph.yaml) is made for this
# panel: 4 cm wide along its slide, 5 cm high.
doors:
  - {id: door, color: yellow, position: [0.25, -0.26, 0.0], size: [0.05, 0.04, 0.05], direction: [0, 1, 0],
     travel: 0.12, open_at: 0.06}

# Across the table, facing the robot: the hand rests palm down above the far half of the
# table, the forearm rises to the elbow behind the table's far edge, the upper arm up to
# the shoulder.
human:
  - {name: hand, shape: box, size: [0.18, 0.09, 0.03], position: [0.78, 0.15, 0.12]}
  - {name: forearm, shape: cylinder, radius: 0.035, from: [0.87, 0.15, 0.125], to: [1.12, 0.15, 0.21]}
  - {name: upper_arm, shape: cylinder, radius: 0.045, from: [1.12, 0.15, 0.21], to: [1.16, 0.20, 0.48]}

# Leo starts at the rest pose of its pose graph (configs/robots/leo/posegraph.yaml):
# forearms forward above the table. (At the neutral configuration its hands hang below the
# table-top plane beside the pedestal, where no arm movement can start without sweeping
# into the table's edge.)
robot:
  initial: {right_shoulder_pitch: 0.2, right_elbow: 1.25, left_shoulder_pitch: 0.2, left_elbow: 1.25,
            right_wrist_roll: 0.6, left_wrist_roll: 0.6}
