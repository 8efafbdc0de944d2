"""The verification stage: certificates (friction by Drake contact-wrench optimisation, and at
speed by a model of edge landings; margin, guaranteed vertex tolerance), the independent checker, and a part's minimum friction.  Names load
on first use, so that ``python -m squeezeroll.verify.checker`` imports nothing but the checker."""
from squeezeroll.models.lazy import lazy_exports

__all__ = lazy_exports(__name__, {
    "certify": "squeezeroll.verify.certify", "CertifyConfig": "squeezeroll.verify.certify",
    "Certificate": "squeezeroll.verify.certificate",
    "FrictionOptions": "squeezeroll.verify.contact_wrench",
    "check": "squeezeroll.verify.checker",
    "part_friction": "squeezeroll.verify.part_friction",
    "friction_curve": "squeezeroll.verify.friction_curve",
    "vertex_guarantee": "squeezeroll.verify.vertex_guarantee",
    "FRICTION_OBJECTIVE": "squeezeroll.verify.friction_objective",
    "dynamic_roll_friction": "squeezeroll.verify.landing", "LandingInertia": "squeezeroll.verify.landing",
})
