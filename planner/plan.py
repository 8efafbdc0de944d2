"""Plans: what the planner emits and every later stage reads.

A Plan holds the part, the conventions it was planned under, the operations (``squeeze``
or ``roll`` by x, part units, x > 0 moves the upper jaw left), the set of state ids after
each operation and the figures that matter to a user (length, jaw-error margin, travel).
"""
import math
from dataclasses import dataclass, field

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.planner.linear import linear_roll
from squeezeroll.planner.objectives import DEFAULT_OBJECTIVE
from squeezeroll.planner.operations import Roll, Squeeze
from squeezeroll.planner.replay import replay
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.planner.problem import Problem
from squeezeroll.planner.search import search

SCHEMA_ID = "squeezeroll.plan/1"


@dataclass
class Plan:
    part: object
    start: str
    roll_set: str
    stroke: float
    operations: tuple        # Squeeze / Roll (planner/operations.py)
    sets: list
    jaw_error_margin: float
    symmetry_order: int
    mechanical_symmetry_order: int
    objective: tuple = DEFAULT_OBJECTIVE
    objective_values: list = field(default_factory=list)
    tie_break_exact: bool = True
    linear: bool = False
    reaches_one_class: bool = True
    #: The states the part is known to be in before the first operation (``edges`` start with
    #: every edge orientation stable), else None; an empty plan ends there.
    initial_states: list = None
    #: What the plan file said of itself (plan_file.RECORDED: length, rolls, final_states, total_travel,
    #: paper_notation, oriented_up_to), for a certificate to judge; None for a plan made in memory,
    #: whose figures are its own by construction.
    recorded: dict = None
    #: Wells shallower than this (part units) were planned as unreliable (models/wells.py); 0: none.
    min_well_depth: float = 0.0
    #: The process it was planned for (models/pose_bands.ToleranceClass; planner/class_plan.py), or
    #: None: certify judges this class unless told another.
    tolerance_class: object = None
    #: The ``tolerance`` objective's figures: ({"length": L, "vertex_tolerance": D}, ...), the
    #: largest vertex error (part units) proven by a plan of at most L operations.
    tolerance_by_length: tuple = ()

    @property
    def length(self):
        """Number of operations, the grasp squeeze included (docs/conventions.md)."""
        return len(self.operations)

    @property
    def final_states(self):
        return list(self.sets[-1]) if self.sets else list(self.initial_states or [])

    @property
    def rolls(self):
        return [op.x for op in self.operations if op.kind == "roll"]

    @property
    def total_travel(self):
        return float(sum(abs(x) for x in self.rolls))

    def paper_notation(self, digits=2):
        """The plan as the paper writes it: ``s, r_2.44, r_1.97`` (s a squeeze, r_x a roll by x)."""
        return ", ".join(op.notation(digits) for op in self.operations) \
            or "(no operation)"

    def oriented_up_to(self):
        """Plain words for the final set."""
        k, g, n = self.symmetry_order, self.mechanical_symmetry_order, len(self.final_states)
        if not self.reaches_one_class:
            return (f"not fully oriented: the smallest set any plan reaches within the stroke has {n} states")
        if k == 1 and g == 2:
            return "oriented (two states a pi turn apart, which parallel jaws cannot tell apart)"
        words = f"oriented up to its {k}-fold symmetry ({n} states)" if k > 1 else f"oriented up to {n} states"
        if g > math.lcm(k, 2):
            words += f"; its jaw-distance function has {g}-fold symmetry, more than its shape"
        return words


def make_plan(part, *, start="any", roll_set="exact", stroke=None, objective=DEFAULT_OBJECTIVE, linear=False,
              mech=None, placement="middle", min_margin=0.0, min_well_depth=0.0):
    """Plan ``part`` (a Part) under the given conventions.  ``mech`` may pass prebuilt Mechanics;
    placement and min_margin (part units) place rolls in their cells; wells shallower than
    min_well_depth (part units) are unreliable (planner.problem.Problem)."""
    problem = Problem(mech=mech if mech is not None else Mechanics(part.hull), start=start, roll_set=roll_set,
                      stroke=stroke, name=part.source or part.name, placement=placement, min_margin=min_margin,
                      min_well_depth=min_well_depth)
    if linear:
        if min_well_depth > 0:
            raise SqueezeRollError("the linear plan takes every well as reliable; plan with min_well_depth 0.")
        x, _, n_rolls = linear_roll(problem)
        ops = (Squeeze(),) + ((Roll(x=x),) * n_rolls if n_rolls else ())
        rep = replay(problem.mech, ops, problem.mech.edge_theta)
        return Plan(part=part, start=start, roll_set=roll_set, stroke=problem.stroke, operations=ops,
                    sets=rep.sets, jaw_error_margin=rep.jaw_error_margin, symmetry_order=problem.symmetry_order,
                    mechanical_symmetry_order=problem.mechanical_symmetry_order, objective=(), linear=True)
    return plan_from_search(part, search(problem, objective))


def plan_from_search(part, res):
    """The Plan of a planner.search.SearchResult."""
    problem = res.problem
    ops = tuple(res.ops)
    margins = [op.margin for op in ops if op.kind == "roll"]
    initial = problem.states_of(problem.all_classes).tolist() if problem.start == "edges" and \
        problem.edges_start_is_goal() else None
    return Plan(part=part, initial_states=initial, start=problem.start, roll_set=problem.roll_set, stroke=problem.stroke, operations=ops,
                sets=res.sets, jaw_error_margin=min(margins) if margins else None,
                symmetry_order=problem.symmetry_order, mechanical_symmetry_order=problem.mechanical_symmetry_order,
                objective=tuple(res.objective), objective_values=res.objective_values,
                tie_break_exact=res.tie_break_exact, reaches_one_class=res.reaches_one_class,
                min_well_depth=problem.min_well_depth)
