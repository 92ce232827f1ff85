selfsim_add_plugin(mapping SOURCES mapper_component.cpp LINK selfsim::mapping)
