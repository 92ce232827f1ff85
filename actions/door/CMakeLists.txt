selfsim_add_plugin(actions_door SOURCES door_library.cpp LINK selfsim::actions)
