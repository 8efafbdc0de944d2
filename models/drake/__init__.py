"""The Drake models: the prism part (an extruded hull, its mass, inertia, SDF and OBJ) and the
scene of the two-jaw gripper with the part on a planar joint."""
