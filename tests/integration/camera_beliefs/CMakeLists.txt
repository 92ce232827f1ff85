# test_integration_camera_beliefs: configs/camera_demo.yaml end to end, and the same run
# recorded to a video (a test-only recorder plugin, cv::VideoWriter) and played back
# through sensor.opencv_camera.
selfsim_add_test_plugin(camera_recorder SOURCES camera_recorder.cpp)
selfsim_add_gtest(test_integration_camera_beliefs "integration:camera_beliefs" camera_beliefs_test.cpp)
add_dependencies(test_integration_camera_beliefs selfsim_plugin_camera_recorder selfsim_plugin_vision
  selfsim_plugin_virtual_camera selfsim_plugin_opencv_camera selfsim_plugin_virtual_world selfsim_plugin_perception
  selfsim_plugin_belief selfsim_plugin_motor selfsim_plugin_collision_guard selfsim_plugin_virtual_robot
  selfsim_plugin_actions_buttons)
# The snapshot test reads the PNG back.
target_link_libraries(test_integration_camera_beliefs PRIVATE ${OpenCV_LIBS})
