# The world's interfaces (VirtualWorld, HumanTruth); the Bullet scene is the world.virtual plugin.
selfsim_add_system(world DEPENDS selfsim::guard)
