# Matching: which of the robot's own movements a person's motion chunk is (thesis 3.2.5).
selfsim_add_system(matching DEPENDS selfsim::segmentation selfsim::motor selfsim::mapping)
