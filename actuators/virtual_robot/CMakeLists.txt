selfsim_add_plugin(virtual_robot SOURCES virtual_robot.cpp LINK selfsim::world)
