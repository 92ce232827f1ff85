selfsim_add_plugin(motor SOURCES motor_component.cpp motor_port.cpp LINK selfsim::motor selfsim::actions)
