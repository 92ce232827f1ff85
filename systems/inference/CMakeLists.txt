# Inference and help (thesis chapter 5): actions in reverse. A recognised motion gives the
# candidate Action Segments, the chosen one fills a simulation context with the person's
# parameters, its goal is evaluated there, and the robot helps when it failed.
selfsim_add_system(inference DEPENDS selfsim::actions)
