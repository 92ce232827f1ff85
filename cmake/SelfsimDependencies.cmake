# The Debian packages selfsim builds against; scripts/install-deps installs them.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
# Robot models (systems/robot): URDF through urdfdom (it brings console_bridge and
# TinyXML), meshes through assimp. Both are private to libselfsim_robot.
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
# The collision guard (systems/guard): Bullet's double-precision build, and only it
# (see systems/guard/README.md). Its cflags carry -DBT_USE_DOUBLE_PRECISION.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
# The UDP motor protocol's CRC-32 (systems/motor/src/udp_protocol.cpp).
find_package(ZLIB REQUIRED)
# The UDP motor link's authentication (systems/motor/src/udp_auth.cpp): libsodium's
# crypto_auth, found with pkg-config (Debian: libsodium-dev).
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
# Cameras and vision (systems/vision and the plugins on it) and
# the CLI's `camera snapshot`; never the kernel.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
