selfsim_add_plugin(collision_guard SOURCES guard_component.cpp LINK selfsim::guard selfsim::motor selfsim::world)
