# sensor.virtual_human: a simulated person with its own body, a motion-capture suit and a
# face, playing a scenario in the virtual world. selfsim_virtual_human_support (the body,
# suit, face, scenario reader and performer) is a static library shared with its tests
# and the benchmark.
add_library(selfsim_virtual_human_support STATIC body.cpp suit.cpp face_model.cpp face_imitation.cpp scenario.cpp
                                                   performer.cpp)
set_target_properties(selfsim_virtual_human_support PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(selfsim_virtual_human_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(selfsim_virtual_human_support PUBLIC selfsim::mocap selfsim::world selfsim::robot yaml-cpp)
selfsim_target_warnings(selfsim_virtual_human_support)

selfsim_add_plugin(virtual_human SOURCES virtual_human_component.cpp LINK selfsim_virtual_human_support)
