# The loader's tests and the deliberately broken plugins they load.
set(fixtures ${CMAKE_CURRENT_SOURCE_DIR}/fixtures)
selfsim_add_test_plugin(fixture_good SOURCES ${fixtures}/good_plugin.cpp)
selfsim_add_test_plugin(fixture_same_types SOURCES ${fixtures}/same_types_plugin.cpp)
selfsim_add_test_plugin(fixture_throws SOURCES ${fixtures}/throwing_register_plugin.cpp)
selfsim_add_test_plugin(fixture_half_throws SOURCES ${fixtures}/half_registered_plugin.cpp)
selfsim_add_test_plugin(fixture_wrong_abi SOURCES ${fixtures}/wrong_abi_plugin.cpp)
selfsim_add_test_plugin(fixture_wrong_size SOURCES ${fixtures}/wrong_manifest_size_plugin.cpp)
selfsim_add_test_plugin(fixture_no_entry SOURCES ${fixtures}/no_entry_plugin.cpp)
selfsim_add_test_plugin(fixture_slow SOURCES ${fixtures}/slow_register_plugin.cpp)
selfsim_add_test_plugin(fixture_lifetime SOURCES ${fixtures}/lifetime_plugin.cpp)
# A component requiring a service nothing provides (the runtime's declared services).
selfsim_add_test_plugin(fixture_requires_service SOURCES ${fixtures}/requires_service_plugin.cpp)
# Percept kinds from plugins: one kind, a plugin clashing with it, one named like a type.
selfsim_add_test_plugin(fixture_percept_kind SOURCES ${fixtures}/percept_kind_plugin.cpp)
selfsim_add_test_plugin(fixture_same_percept_kind SOURCES ${fixtures}/same_percept_kind_plugin.cpp)
selfsim_add_test_plugin(fixture_kind_named_like_type SOURCES ${fixtures}/kind_named_like_type_plugin.cpp)
# Not a shared object: a text file with a plugin's name.
file(WRITE ${SELFSIM_TEST_PLUGIN_DIR}/selfsim_fixture_not_elf.so "this is not a shared object\n")

file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
selfsim_add_gtest(test_core_plugin "core:plugin" ${sources})
add_dependencies(test_core_plugin
  selfsim_plugin_fixture_good selfsim_plugin_fixture_same_types selfsim_plugin_fixture_throws
  selfsim_plugin_fixture_half_throws selfsim_plugin_fixture_wrong_abi selfsim_plugin_fixture_wrong_size
  selfsim_plugin_fixture_no_entry selfsim_plugin_fixture_slow selfsim_plugin_fixture_lifetime
  selfsim_plugin_fixture_percept_kind selfsim_plugin_fixture_same_percept_kind
  selfsim_plugin_fixture_kind_named_like_type selfsim_plugin_example)
