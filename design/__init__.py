"""The design stage: the smallest change to a drawing's hull (a chamfer, a tab, a moved vertex)
after which a certified plan meets every goal a designer sets (friction, plan length, one pose, a
process's tolerances, no marginal state, deep wells); docs/design.md.  Names load on first use."""
from squeezeroll.models.lazy import lazy_exports

__all__ = lazy_exports(__name__, {
    "design": "squeezeroll.design.search",
    "Limits": "squeezeroll.design.search",
    "DesignResult": "squeezeroll.design.search",
    "Goals": "squeezeroll.design.goals",
    "judge": "squeezeroll.design.goals",
    "Family": "squeezeroll.design.changes",
    "Change": "squeezeroll.design.changes",
    "apply_change": "squeezeroll.design.changes",
})
