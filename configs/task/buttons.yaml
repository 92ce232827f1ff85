# The robot's declared knowledge of the button task (configs/worlds/buttons.yaml): what
# it is told, not what it perceives. Vision sees coloured buttons and labels every one
# "button"; this file says which colour is which object and which one locks which
# ("When the red button is on, the blue button is not pressable"). Read by belief.system:
#   - {name: beliefs, type: belief.system,
#      params: {world_view: true, task_knowledge: task/buttons.yaml}}
# whose world view then shows the belief of each listed colour under the colour's name
# here ("red": the name the robot was told, also the virtual world's and the guard's name
# for it), with the class written here and the relations to the related colours: the lock
# gets locks = @blue, the button gets lock_of = @red and locked = whether its lock is
# believed lit.
#
# Format:
#   description: text                                          (optional)
#   objects: a mapping from colours (BeliefState::colour_name, the colour percepts'
#     names) to {class: CLASS, locks: COLOUR, locked_by: COLOUR}
#       class is required; locks / locked_by (either side is enough) name another listed
#       colour. A lock locks one object and an object has one lock. Colours and classes
#       are letters, digits and underscores.
#     name: what the robot calls it (default: its colour); also the virtual world's and the
#       guard's name for it
#     slides: {closed_at: [x, y, z], toward: [dx, dy, 0], open_after: M}  a sliding door:
#       where its panel's top face is when closed, the way it slides open, and how far it
#       must have slid to be open (the world view's `open`)
description: the red button locks the blue one; green is free

objects:
  red: {class: lock, locks: blue}
  blue: {class: button}
  green: {class: button}
