"""Part models and the exact squeeze/roll mechanics (paper Sec. III-IV).

Notation (Drake's monogram style): a prefix says the quantity, the letters after it
the frames/points.  ``theta_WP`` is the part P's orientation in the jaw (world) frame W,
``p_WC0`` the lower contact point (jaw 0) in W, ``f_C1_W`` the force at the upper contact
expressed in W.  For example ``p_WV = R(theta_WP) @ p_PV + p_WPo`` places vertex V.

The paper's notation and ours (models/mechanics.Mechanics; angles rad, lengths part units):

==================  =====================================================================
paper               here
==================  =====================================================================
d(theta)            ``jaw_distance(theta)``: the jaw distance (the part's height between
                    the jaws after turning it by theta)
squeeze function    ``squeeze(theta)``: the state id a squeeze takes theta to
roll function       ``roll_theta(theta, x)`` (before the squeeze), ``roll_state(theta, x)``
F(theta)            ``F(theta)``: the jaw travel that rolls the part from 0 to theta
                    (``dx = d dtheta``), lifted; ``F_inverse`` its inverse
X_rev               ``X_rev``: the travel of one full turn (2 x the perimeter)
edge orientations   ``edge_theta`` (sorted), ``edge_F`` their F; ``edge_orientation_label`` [e, j]
states [e, j]       ``state_theta``, ``state_F``, ``state_label``; ``num_states`` (the paper's m)
                    = how many; ``state_edge`` their edge-orientation indices
maxima of d         ``max_theta``, ``max_F`` (the basins' borders)
critical points     ``thresholds(theta, lo, hi)``: the roll distances at which the outcome
                    changes (a maximum of d reached)
contact phase k     between ``edge_theta[k]`` and the next: lower / upper contact vertices
                    ``lower_vertex[k]``, ``upper_vertex[k]``, contact line length
                    ``contact_length[k]``, its angle ``beta``
                    from +x (``beta_start[k]`` at the phase start), ``dtheta[k]`` long
==================  =====================================================================

Units: every length is in the part file's own ``units``; angles are radians.  Nothing here
imports Drake; the mechanics need only numpy and scipy.
"""
from squeezeroll.models.lazy import lazy_exports

__all__ = lazy_exports(__name__, {
    "SqueezeRollError": "squeezeroll.models.errors", "Part": "squeezeroll.models.part",
    "load_part": "squeezeroll.models.formats.part_files", "make_part": "squeezeroll.models.part",
    "bundled_part": "squeezeroll.models.formats.part_files",
    "Mechanics": "squeezeroll.models.mechanics", "wrap_angle": "squeezeroll.models.mechanics",
    "random_polygon": "squeezeroll.models.random_part", "ToleranceClass": "squeezeroll.models.pose_bands",
    "PoseBands": "squeezeroll.models.pose_bands",
})
