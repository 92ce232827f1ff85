# test_plugins_vision: the vision chain, the calibration file and the overhead renderer
# directly (so it links the helpers' static library), and percept.vision in a run.
selfsim_add_gtest(test_plugins_vision "plugin:vision" vision_test.cpp robot_render_test.cpp door_vision_test.cpp)
target_link_libraries(test_plugins_vision PRIVATE selfsim::vision)
add_dependencies(test_plugins_vision selfsim_plugin_vision selfsim_plugin_virtual_camera selfsim_plugin_virtual_world)
