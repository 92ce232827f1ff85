# Robot models: URDF (urdfdom) and meshes (assimp), forward kinematics, the run's model cache.
selfsim_add_system(robot PRIVATE_LINK urdfdom::urdfdom_model assimp::assimp)
