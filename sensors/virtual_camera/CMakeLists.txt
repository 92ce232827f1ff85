# sensor.virtual_camera: the virtual world through an overhead camera (OpenCV rendering).
selfsim_add_plugin(virtual_camera SOURCES virtual_camera.cpp LINK selfsim_vision_support)
target_compile_options(selfsim_plugin_virtual_camera PRIVATE -Wall -Wextra -Wpedantic)
