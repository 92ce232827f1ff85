# sensor.virtual_camera: the virtual world through an overhead camera (OpenCV rendering).
selfsim_add_plugin(virtual_camera SOURCES virtual_camera.cpp LINK selfsim::vision)
