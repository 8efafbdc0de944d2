"""squeezeroll trajectories stage."""
