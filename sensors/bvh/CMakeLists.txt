selfsim_add_plugin(bvh SOURCES bvh_file_sensor.cpp bvh_stream_sensor.cpp bvh_plugin.cpp LINK selfsim::mocap)
