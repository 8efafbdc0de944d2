"""squeezeroll tools stage."""
