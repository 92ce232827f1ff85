# Segmentation: the person's end-effector stream cut at pauses (thesis 3.2.4).
selfsim_add_system(segmentation)
