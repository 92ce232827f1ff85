# sensor.opencv_camera: a camera device or a video file through cv::VideoCapture.
selfsim_add_plugin(opencv_camera SOURCES opencv_camera.cpp LINK selfsim_vision_support)
target_compile_options(selfsim_plugin_opencv_camera PRIVATE -Wall -Wextra -Wpedantic)
