# The Motor System: pose graph, blended poses, movement player, upsampler, UDP protocol (CRC-32 from zlib)
# and its authentication (libsodium's crypto_auth: PkgConfig::SODIUM, cmake/SelfsimDependencies.cmake).
selfsim_add_system(motor DEPENDS selfsim::guard selfsim::robot PRIVATE_LINK yaml-cpp ZLIB::ZLIB PkgConfig::SODIUM)
