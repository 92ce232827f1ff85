# test_systems_guard (label system:guard): the collision guard, and `selfsim guard` run as a
# user runs it. Its own CMakeLists.txt for the path of its data folder.
file(GLOB guard_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
selfsim_add_gtest(test_systems_guard "system:guard" ${guard_test_sources})
target_compile_definitions(test_systems_guard PRIVATE GUARD_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
