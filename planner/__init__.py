"""squeezeroll planner stage."""
