# test_plugins_vision: the vision chain, the calibration file and the overhead renderer
# directly (so it links the helpers' static library), and percept.vision in a run.
selfsim_add_gtest(test_plugins_vision "plugin:vision" test_vision.cpp test_robot_render.cpp)
target_link_libraries(test_plugins_vision PRIVATE selfsim_vision_support)
add_dependencies(test_plugins_vision selfsim_plugin_vision selfsim_plugin_virtual_camera selfsim_plugin_virtual_world)
