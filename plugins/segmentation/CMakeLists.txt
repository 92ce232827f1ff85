selfsim_add_plugin(segmentation SOURCES segmenter_component.cpp LINK selfsim::segmentation selfsim::mapping)
