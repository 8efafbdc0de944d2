"""The planner stage: shortest sensorless squeeze-roll plans over sets of states (paper Sec. IV),
their replay with the kinematics, and plan files.  Names load on first use."""
from squeezeroll.models.lazy import lazy_exports

__all__ = lazy_exports(__name__, {
    "Plan": "squeezeroll.planner.plan",
    "make_plan": "squeezeroll.planner.plan",
    "Problem": "squeezeroll.planner.problem",
    "search": "squeezeroll.planner.search",
    "shortest_length": "squeezeroll.planner.search",
    "replay": "squeezeroll.planner.replay",
    "start_orientations": "squeezeroll.planner.replay",
    "read_plan": "squeezeroll.planner.plan_file",
    "write_plan": "squeezeroll.planner.plan_file",
    "Squeeze": "squeezeroll.planner.operations",
    "Roll": "squeezeroll.planner.operations",
    "DEFAULT_OBJECTIVE": "squeezeroll.planner.objectives",
    "plan_for_class": "squeezeroll.planner.class_plan",
    "most_tolerant_plan": "squeezeroll.planner.class_plan",
})
