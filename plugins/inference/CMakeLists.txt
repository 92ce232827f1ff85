# infer.help, and TrialPicture (trial_picture.cpp), which draws a trial with OpenCV in the
# overhead renderer's colours: both through selfsim::vision, as plugins/vision links it.
selfsim_add_plugin(inference SOURCES help_component.cpp trial_picture.cpp LINK selfsim::inference selfsim::matching selfsim::segmentation selfsim::vision)
