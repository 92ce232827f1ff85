selfsim_add_plugin(udp_motor SOURCES udp_motor_driver.cpp udp_motor_plugin.cpp LINK selfsim::motor)
