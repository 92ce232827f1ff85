selfsim_add_plugin(belief SOURCES belief_system_component.cpp LINK selfsim::belief selfsim::mapping)
