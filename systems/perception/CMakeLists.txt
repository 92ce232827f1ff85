# The Perception System: percepts, percept trees from YAML, percept kinds from plugins.
selfsim_add_system(perception PRIVATE_LINK yaml-cpp)
