"""Robustness of a plan to manufacturing: does it still orient parts whose vertices are off?

Each sample moves every input vertex by a uniform random vector of the disc of radius D
(part units), re-derives the hull and the mechanics, and replays the plan's operations
from that part's own starts.  A sample passes when it ends in the same final set; when it
does not, the first operation whose set differs from the nominal part's is recorded.  States are compared by what they are physically, not by
number: the input vertex that starts the edge lying flat, and the jaw it lies on.
"""
from dataclasses import dataclass

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.planner.replay import replay, start_orientations


def state_identities(nominal, mech, tolerance):
    """Identity of each state of ``mech`` (a part with vertices off by up to ``tolerance``): the id
    of the nominal Mechanics' state nearest to it in orientation when the two are as close as
    the vertex error can turn an edge (4 x tolerance / the shortest edge, rad) and closer than
    half the gap to that state's neighbours; else ("new", theta)."""
    ref = nominal.theta_S
    gap = np.diff(np.concatenate([ref, ref[:1] + 2 * np.pi]))
    edges = np.roll(nominal.hull, -1, axis=0) - nominal.hull
    turn = 4.0 * tolerance / float(np.hypot(edges[:, 0], edges[:, 1]).min())
    reach = np.minimum(0.5 * np.minimum(gap, np.roll(gap, 1)), turn)
    out = []
    for theta in mech.theta_S:
        d = np.abs(np.mod(theta - ref + np.pi, 2 * np.pi) - np.pi)
        k = int(np.argmin(d))
        out.append(k if d[k] < reach[k] else ("new", round(float(theta), 9)))
    return out


def _named_sets(nominal, mech, sets, tolerance):
    ids = state_identities(nominal, mech, tolerance)
    # Two states of a perturbed part may be one nominal state (parallel edges split): a set.
    return [sorted({ids[s] for s in st}, key=str) for st in sets]


@dataclass
class ToleranceResult:
    """D (part units), samples, failures; first_failing_operation per failure (1-based);
    smallest_failing_displacement (part units, the largest vertex move of the mildest failure);
    smallest_margin among the passing samples (part units)."""
    tolerance: float
    samples: int
    failures: int
    first_failing_operation: dict
    smallest_failing_displacement: float
    smallest_margin: float

    def to_dict(self):
        return {"vertex_tolerance": self.tolerance, "samples": self.samples, "failures": self.failures,
                "first_failing_operation": {str(k): v for k, v in sorted(self.first_failing_operation.items())},
                "smallest_failing_displacement": self.smallest_failing_displacement,
                "smallest_margin": self.smallest_margin}


def check_vertex_tolerance(plan, mech, tolerance, *, samples=200, seed=0, any_samples=512):
    """Replay ``plan`` on ``samples`` perturbed copies of its part (vertices moved <= tolerance)."""
    if not (np.isfinite(tolerance) and tolerance > 0):
        raise SqueezeRollError(f"--vertex-tolerance must be a positive length; given {tolerance!r}.")
    part = plan.part
    nominal = replay(mech, plan.operations, start_orientations(mech, plan.start, samples=any_samples, seed=seed))
    want = _named_sets(mech, mech, nominal.sets, tolerance)
    rng = np.random.default_rng(seed)
    failures, first, mildest, smallest_margin = 0, {}, np.inf, np.inf
    for _ in range(samples):
        r = tolerance * np.sqrt(rng.random(len(part.vertices)))
        a = rng.uniform(0, 2 * np.pi, len(part.vertices))
        move = np.column_stack([r * np.cos(a), r * np.sin(a)])
        try:
            bent = part.with_vertices(part.vertices + move)
            bent_mech = Mechanics(bent.hull)
            rep = replay(bent_mech, plan.operations,
                         start_orientations(bent_mech, plan.start, samples=any_samples, seed=seed))
            got = _named_sets(mech, bent_mech, rep.sets, tolerance)
        except (SqueezeRollError, AssertionError):  # the hull itself broke apart
            got = None
        if got is not None and got[-1:] == want[-1:]:
            if rep.jaw_error_margin is not None:
                smallest_margin = min(smallest_margin, rep.jaw_error_margin)
            continue
        failures += 1
        op = 1 if got is None else next(i + 1 for i, (g, w) in enumerate(zip(got, want)) if g != w)
        # (the first operation whose set differs from the nominal part's)
        first[op] = first.get(op, 0) + 1
        mildest = min(mildest, float(np.hypot(move[:, 0], move[:, 1]).max()))
    return ToleranceResult(tolerance=float(tolerance), samples=samples, failures=failures,
                           first_failing_operation=first,
                           smallest_failing_displacement=None if failures == 0 else mildest,
                           smallest_margin=None if not np.isfinite(smallest_margin) else float(smallest_margin))
