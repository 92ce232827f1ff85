# Motion capture: BVH clips, mocap and face frames, suit mappings.
selfsim_add_system(mocap)
