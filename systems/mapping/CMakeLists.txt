# Body mapping: from what the robot perceives of a person onto its own joints (thesis 3.2).
selfsim_add_system(mapping DEPENDS selfsim::mocap selfsim::robot selfsim::actions PUBLIC_LINK yaml-cpp)
