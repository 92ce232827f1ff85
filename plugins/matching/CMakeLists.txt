selfsim_add_plugin(matching SOURCES matcher_component.cpp LINK selfsim::matching selfsim::segmentation selfsim::motor)
