# test_actuators_udp_motor (label actuator:udp_motor): actuator.udp_motor against a motor
# server in the test process. Its own CMakeLists.txt so the plugin is built first.
file(GLOB udp_motor_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
selfsim_add_gtest(test_actuators_udp_motor "actuator:udp_motor" ${udp_motor_test_sources})
add_dependencies(test_actuators_udp_motor selfsim_plugin_udp_motor)
