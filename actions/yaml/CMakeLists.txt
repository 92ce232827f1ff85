selfsim_add_plugin(actions_yaml SOURCES yaml_library.cpp LINK selfsim::actions yaml-cpp)
