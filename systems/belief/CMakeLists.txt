# The Belief System: beliefs with history, merge metrics, a WorldView over beliefs, task knowledge.
selfsim_add_system(belief DEPENDS selfsim::perception selfsim::actions PRIVATE_LINK yaml-cpp)
