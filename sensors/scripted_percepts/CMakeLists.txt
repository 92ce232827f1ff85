selfsim_add_plugin(scripted_percepts SOURCES scripted_percepts.cpp LINK selfsim::perception yaml-cpp)
