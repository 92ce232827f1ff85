# test_plugins_perception: percept.tree in runs, with percepts from the core's kinds and
# from a test plugin's kind (pressure_plugin/: percept.pressure, a pad sensor and a probe).
selfsim_add_test_plugin(perception_test_pressure SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/pressure_plugin/pressure_plugin.cpp)
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
selfsim_add_gtest(test_plugins_perception "plugin:perception" ${sources})
add_dependencies(test_plugins_perception selfsim_plugin_perception selfsim_plugin_scripted_percepts
                 selfsim_plugin_perception_test_pressure)
