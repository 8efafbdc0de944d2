"""squeezeroll verify stage."""
