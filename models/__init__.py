"""Part models and the exact squeeze/roll mechanics (paper Sec. III-IV).

Notation (Drake's monogram style): a prefix says the quantity, the letters after it
the frames/points.  ``theta_WP`` is the part P's orientation in the jaw (world) frame W,
``p_WC0`` the lower contact point (jaw 0) in W, ``f_C1_W`` the force at the upper contact
expressed in W.  For example ``p_WV = R(theta_WP) @ p_PV + p_WPo`` places vertex V.

Units: every length is in the part file's own ``units``; angles are radians.  Nothing here
imports Drake; the mechanics need only numpy and scipy.
"""
from squeezeroll.models.lazy import lazy_exports

__all__ = lazy_exports(__name__, {
    "SqueezeRollError": "squeezeroll.models.errors", "Part": "squeezeroll.models.part",
    "load_part": "squeezeroll.models.part", "make_part": "squeezeroll.models.part",
    "Mechanics": "squeezeroll.models.mechanics", "wrap_angle": "squeezeroll.models.mechanics",
    "random_polygon": "squeezeroll.models.random_part",
})
