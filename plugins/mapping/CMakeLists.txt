selfsim_add_plugin(mapping SOURCES mapper_component.cpp babbling_component.cpp imitation_component.cpp
                   retarget_component.cpp face_babbling_component.cpp face_mapper_component.cpp
                   LINK selfsim::mapping selfsim::motor selfsim::guard)
