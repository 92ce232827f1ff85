# percept.vision and the OpenCV helpers the camera plugins share: selfsim_vision_support
# (calibration files, the overhead renderer, the vision chain), a static library linked
# into sensor.virtual_camera, sensor.opencv_camera, percept.vision, their tests and the
# benchmark. The core library does not depend on OpenCV.
add_library(selfsim_vision_support STATIC calibration.cpp overhead_renderer.cpp vision_chain.cpp)
set_target_properties(selfsim_vision_support PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(selfsim_vision_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(selfsim_vision_support SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(selfsim_vision_support PUBLIC selfsim::core ${OpenCV_LIBS})
target_compile_options(selfsim_vision_support PRIVATE -Wall -Wextra -Wpedantic)

selfsim_add_plugin(vision SOURCES vision_component.cpp LINK selfsim_vision_support)
target_compile_options(selfsim_plugin_vision PRIVATE -Wall -Wextra -Wpedantic)
