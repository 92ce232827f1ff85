selfsim_add_plugin(perception SOURCES percept_tree_component.cpp LINK selfsim::perception)
