# The collision guard: Bullet's double-precision build only (its cflags carry
# -DBT_USE_DOUBLE_PRECISION), the allowed-collision sets, the command type actuators accept.
selfsim_add_system(guard DEPENDS selfsim::robot PRIVATE_LINK PkgConfig::BULLET yaml-cpp)
