# Vision (OpenCV): camera calibration files, the overhead renderer, the vision chain.
selfsim_add_system(vision DEPENDS selfsim::perception selfsim::world PUBLIC_LINK ${OpenCV_LIBS} PRIVATE_LINK yaml-cpp)
