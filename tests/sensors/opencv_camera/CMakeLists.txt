# test_sensors_opencv_camera: sensor.opencv_camera on video files written with
# cv::VideoWriter (so it links OpenCV and the vision helpers to render the frames).
selfsim_add_gtest(test_sensors_opencv_camera "sensor:opencv_camera" opencv_camera_test.cpp)
target_link_libraries(test_sensors_opencv_camera PRIVATE selfsim::vision)
add_dependencies(test_sensors_opencv_camera selfsim_plugin_vision selfsim_plugin_opencv_camera)
