selfsim_add_plugin(actions_buttons SOURCES buttons_library.cpp LINK selfsim::actions)
