# sensor.opencv_camera: a camera device or a video file through cv::VideoCapture.
selfsim_add_plugin(opencv_camera SOURCES opencv_camera.cpp LINK selfsim::vision)
