# The Belief System: beliefs with history, merge metrics, a WorldView over beliefs.
selfsim_add_system(belief DEPENDS selfsim::perception selfsim::actions)
