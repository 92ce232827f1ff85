# world.virtual: the virtual world (a Bullet scene; Bullet's double-precision build only,
# whose imported target carries -DBT_USE_DOUBLE_PRECISION).
selfsim_add_plugin(virtual_world
  SOURCES
    world_file.cpp
    bullet_scene.cpp
    button_logic.cpp
    door_logic.cpp
    bullet_world.cpp
    ground_truth_view.cpp
    virtual_world_component.cpp
  LINK selfsim::world selfsim::actions PkgConfig::BULLET yaml-cpp)
