# test_plugins_virtual_world: world.virtual through its plugin (built first).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
selfsim_add_gtest(test_plugins_virtual_world "plugin:virtual_world" ${sources})
add_dependencies(test_plugins_virtual_world selfsim_plugin_virtual_world)
