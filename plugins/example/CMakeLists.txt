selfsim_add_plugin(example SOURCES example_plugin.cpp)
