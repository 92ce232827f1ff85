# test_integration_virtual_human_bvh: the virtual human's button scenario recorded to BVH
# (record_bvh) and played back through sensor.bvh_file and sensor.bvh_stream (loopback
# TCP) with the live readings; `selfsim bvh export` and `bvh info` on the command line.
# The probe that keeps every frame is registered in the test process (no test plugin).
selfsim_add_gtest(test_integration_virtual_human_bvh "integration:virtual_human_bvh" virtual_human_bvh_test.cpp)
add_dependencies(test_integration_virtual_human_bvh selfsim_plugin_virtual_world selfsim_plugin_virtual_human
  selfsim_plugin_bvh selfsim)
