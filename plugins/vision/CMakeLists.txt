# percept.vision: the vision chain of systems/vision as a percept component.
selfsim_add_plugin(vision SOURCES vision_component.cpp LINK selfsim::vision)
