selfsim_add_plugin(actions_blocks SOURCES blocks_library.cpp LINK selfsim::actions)
