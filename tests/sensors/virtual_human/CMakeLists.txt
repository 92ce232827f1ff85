# test_sensors_virtual_human: the body, suit, face, scenario reader and performer alone, and
# sensor.virtual_human in runs with world.virtual.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
selfsim_add_gtest(test_sensors_virtual_human "sensor:virtual_human" ${sources})
target_link_libraries(test_sensors_virtual_human PRIVATE selfsim_virtual_human_support)
add_dependencies(test_sensors_virtual_human selfsim_plugin_virtual_human selfsim_plugin_virtual_world selfsim_plugin_bvh
                 selfsim_plugin_motor selfsim_plugin_collision_guard selfsim_plugin_virtual_robot)
