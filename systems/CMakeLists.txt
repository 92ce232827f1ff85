# The thesis's systems, one library each (selfsim::NAME), in dependency order: each stands
# on the kernel and on the systems before it that it names.
add_subdirectory(robot)
add_subdirectory(guard)
add_subdirectory(world)
add_subdirectory(motor)
add_subdirectory(mocap)
add_subdirectory(perception)
add_subdirectory(actions)
add_subdirectory(mapping)
add_subdirectory(segmentation)
add_subdirectory(matching)
add_subdirectory(belief)
add_subdirectory(vision)
