"""squeezeroll reports stage."""
