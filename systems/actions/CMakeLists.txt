# The Action System (tuples, groups) and Segmentable Actions (conditions, segments, executive).
selfsim_add_system(actions)
