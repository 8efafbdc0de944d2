"""The checker's proof of an etch-bias guarantee made cell by cell: verify/checker_bias.py.

The checker re-proves every cell in balls around its own rational biased hull: a certificate's
guarantee is VERIFIED, and one raised past its cells, or with cells stretched over a bias at which
a replayed member breaks (the scan of verify/tolerance.py finds it), is REFUTED.
"""
import copy
import functools
import json
from fractions import Fraction

import numpy as np
import pytest

from squeezeroll.models.formats.part_files import bundled_part
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.pose_bands import biased_hull
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.verify import checker
from squeezeroll.verify.certify import CertifyConfig, certify
from squeezeroll.verify.checker_bias import biased_rational_hull, well_depths
from squeezeroll.verify.tolerance import breaks, smallest_breaking_scalar
from squeezeroll.verify.vertex_guarantee import largest_upper

#: A random 12-gon (seed 2002) whose default plan breaks at a bias the scan finds, and whose biased
#: parts inside the guarantee have other states than the drawing (an unstable edge orientation
#: turns stable): the final test is the drawing's.
PART = (12, 2002, 3)
#: Far from degenerate: the rational hull's vertices lie this close (part units) to the exact bias.
ROUND_OFF = 1e-12


@functools.lru_cache(maxsize=None)
def _planned():
    part = make_part(random_polygon(*PART), units="um")
    mech = Mechanics(part.hull)
    return part, mech, make_plan(part, mech=mech)


@functools.lru_cache(maxsize=None)
def _cert_cached(judged_bias=None):
    part, mech, plan = _planned()
    config = CertifyConfig(tolerance_curves=False, etch_bias=judged_bias)
    return json.dumps(certify(plan, mech, config).to_dict())


def _cert(judged_bias=None):
    return json.loads(_cert_cached(judged_bias))


def _breaking_bias():
    part, mech, plan = _planned()
    rep = replay(mech, plan.operations, start_orientations(mech, plan.start))
    return smallest_breaking_scalar(plan, mech, rep, "etch_bias", largest_upper(mech)["etch_bias"]).value


def test_the_guarantee_is_verified_cell_by_cell():
    d = _cert()
    bias = d["vertex_tolerance"]["etch_bias"]
    assert len(bias["cells"]) > 2 and bias["guaranteed"] > 0
    status, lines = checker.check(d)
    assert status == 0, lines[:3]
    assert any(line.startswith("  - etch bias") and f"{len(bias['cells'])} cells along the bias" in line for line in lines)


def test_the_biased_parts_inside_the_guarantee_have_other_states():
    # (the premise of PART: the checker judges those cells against the drawing's final poses)
    _, mech, _ = _planned()
    cells = _cert()["vertex_tolerance"]["etch_bias"]["cells"]
    others = [c for c in cells if len(Mechanics(biased_hull(mech.hull, 0.5 * sum(c))).state_theta) != mech.num_states]
    assert others


def _raised(d, f, stretch):
    """``d`` with its etch-bias guarantee times f; with ``stretch``, its outermost cells stretched to +-f B."""
    out = copy.deepcopy(d)
    tol = out["vertex_tolerance"]
    B = f * tol["etch_bias"]["guaranteed"]
    tol["etch_bias"]["guaranteed"] = tol["etch_bias_guaranteed"] = B
    if stretch:
        cells = tol["etch_bias"]["cells"]
        cells[0][0], cells[-1][1] = min(cells[0][0], -B), max(cells[-1][1], B)
    return out


@pytest.mark.parametrize("f", [1.001, 1.5])
def test_a_guarantee_raised_past_its_cells_is_refuted(f):
    status, lines = checker.check(_raised(_cert(), f, stretch=False))
    assert status == 1 and lines[0].startswith("REFUTED") and "do not cover [-B, B]" in lines[0], lines[0]


def test_cells_stretched_over_a_breaking_bias_are_refuted():
    d = _cert()
    b = _breaking_bias()
    _, mech, plan = _planned()
    rep = replay(mech, plan.operations, start_orientations(mech, plan.start))
    assert breaks(plan, mech, rep, biased_hull(mech.hull, b)) is not None  # the truth: that member breaks
    f = 1.05 * abs(b) / d["vertex_tolerance"]["etch_bias"]["guaranteed"]
    status, lines = checker.check(_raised(d, f, stretch=True))
    assert status == 1 and lines[0].startswith("REFUTED") and "does not prove it" in lines[0], lines[0]


@pytest.mark.parametrize("edit", ["gap", "overlap", "reversed", "with a vertex error", "pose band"])
def test_inconsistent_cells_are_refuted(edit):
    d = _cert()
    rec = d["vertex_tolerance"]["etch_bias"]
    cells = rec["cells"]
    if edit == "gap":
        del cells[len(cells) // 2]
    elif edit == "overlap":
        cells[1][0] = 0.5 * (cells[0][0] + cells[0][1])
    elif edit == "reversed":
        cells.reverse()
    elif edit == "with a vertex error":
        rec["with"]["vertex_error"] = 1e-9
    else:
        rec["pose_within_rad"] += 1e-6
    status, lines = checker.check(d)
    assert status == 1 and lines[0].startswith("REFUTED"), lines[0]


def test_a_judged_bias_class_beyond_one_proof_is_proven_in_cells_and_verified():
    B = 0.9 * _cert()["vertex_tolerance"]["etch_bias_guaranteed"]
    d = _cert(B)
    checked = d["vertex_tolerance"]["checked"]
    assert d["certified"] and checked["verdict"] == "proven" and checked["cells"]
    status, lines = checker.check(d)
    assert status == 0 and any(line.startswith("  - judged class") and "cells along the bias" in line
                               for line in lines), lines
    checked["etch_bias"] = d["config"]["etch_bias"] = 1.2 * B  # the class asked (and recorded) past its cells
    status, lines = checker.check(d)
    assert status == 1 and "do not cover" in lines[0], lines[0]


def test_the_rational_biased_hull_is_the_bias_with_exact_edge_directions():
    _, mech, _ = _planned()
    V = checker.Hull(mech.hull.tolist()).V
    for c in (Fraction(-1, 20), Fraction(0), Fraction(3, 100)):
        P, D = biased_rational_hull(V, c)
        n = len(P)
        assert np.max(np.abs(np.array(P, dtype=float) - biased_hull(mech.hull, float(c)))) < ROUND_OFF
        assert 0 <= D < ROUND_OFF
        for i in range(n):  # every edge exactly parallel to the drawing's and the same way round
            e = [P[(i + 1) % n][k] - P[i][k] for k in (0, 1)]
            f = [Fraction(int(V[(i + 1) % n][k].p), int(V[(i + 1) % n][k].q)) - Fraction(int(V[i][k].p), int(V[i][k].q))
                 for k in (0, 1)]
            assert e[0] * f[1] - e[1] * f[0] == 0 and e[0] * f[0] + e[1] * f[1] > 0


def test_well_depths_of_a_hull_are_the_checkers_own():
    # (the checker derives the drawing's depths from its basins; checker_bias.well_depths from the maxima around each
    # state, for a biased hull: the two must agree on the drawing)
    ck = checker.Checker(_cert())
    mine = well_depths(ck.h)
    assert len(mine) == len(ck.depths) and all(abs(a - b) < 1e-12 for a, b in zip(mine, ck.depths))


def test_a_part_with_a_flat_edge_is_verified_cell_by_cell():
    # The triangle's edge 0 is horizontal: both its ends keep one exact rational y in every biased hull, so
    # the checker's contact line between them has a y difference of exactly 0 (a ball around it).
    part = bundled_part("triangle")
    mech = Mechanics(part.hull)
    d = json.loads(json.dumps(certify(make_plan(part, mech=mech), mech, CertifyConfig()).to_dict()))
    assert d["vertex_tolerance"]["etch_bias"]["cells"]
    status, lines = checker.check(d)
    assert status == 0, lines[:2]
