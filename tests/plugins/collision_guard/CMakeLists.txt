# test_plugins_collision_guard: guard.collision in whole runs of Leo in the virtual world,
# with a test plugin that sends scripted (and bad) joint targets and probes what reaches
# the robot.
selfsim_add_test_plugin(motor_path_probes SOURCES motor_path_probes.cpp)
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
selfsim_add_gtest(test_plugins_collision_guard "plugin:collision_guard" ${sources})
add_dependencies(test_plugins_collision_guard selfsim_plugin_motor_path_probes selfsim_plugin_collision_guard
                 selfsim_plugin_virtual_world selfsim_plugin_virtual_robot selfsim_plugin_motor)
