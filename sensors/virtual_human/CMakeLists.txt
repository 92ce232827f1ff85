# sensor.virtual_human: a simulated person with its own body, a motion-capture suit and a
# face, playing a scenario in the virtual world. selfsim_virtual_human_support (the body,
# suit, face, scenario reader and performer) is a static library shared with its tests
# and the benchmark.
add_library(selfsim_virtual_human_support STATIC body.cpp suit.cpp face_model.cpp scenario.cpp performer.cpp)
set_target_properties(selfsim_virtual_human_support PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(selfsim_virtual_human_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(selfsim_virtual_human_support PUBLIC selfsim::core yaml-cpp)
target_compile_options(selfsim_virtual_human_support PRIVATE -Wall -Wextra -Wpedantic)

selfsim_add_plugin(virtual_human SOURCES virtual_human_component.cpp LINK selfsim_virtual_human_support)
target_compile_options(selfsim_plugin_virtual_human PRIVATE -Wall -Wextra -Wpedantic)
