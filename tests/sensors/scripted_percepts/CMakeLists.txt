# test_sensors_scripted_percepts (label sensor:scripted_percepts): sensor.scripted_percepts
# loaded alone (tests/support/component_rig.hpp): its scenario files, read and played.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
selfsim_add_gtest(test_sensors_scripted_percepts "sensor:scripted_percepts" ${sources})
add_dependencies(test_sensors_scripted_percepts selfsim_plugin_scripted_percepts)
