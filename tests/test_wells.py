"""Potential wells and unreliable squeezes (models/wells.py, plan --min-well-depth).

Independent truth: the depths in closed form for the 3 x 1 rectangle, and a brute-force
breadth-first search over all 2^m sets with the nondeterministic squeeze applied state by state,
against the planner's shortest length (arc table and layered search) and its replayed plan.
"""
import math

import numpy as np
import pytest

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.models.rollsets import exact_cells
from squeezeroll.models.symmetry import is_one_class
from squeezeroll.models.wells import relied_well, shallow_well_warning, squeeze_spread, well_depths
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.problem import Problem
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.planner.search import shortest_length
from squeezeroll.tools.cli import main
from shapes import CHAMFERED_SQUARE, RECT, bfs_depth

#: The 3 x 1 rectangle of docs/conventions.md.


def test_rectangle_depths_in_closed_form():
    # Lying on a long edge, d = 1; on a short edge, d = 3; the maxima between are the diagonal.
    depth = well_depths(Mechanics(np.array(RECT, dtype=float)))
    diag = math.sqrt(10.0)
    assert depth == pytest.approx([diag - 1, diag - 3, diag - 1, diag - 3], rel=1e-12)


def test_a_chamfer_is_a_shallow_well_in_closed_form():
    # Lying on the chamfer (the line x + y = 195) d is its distance 195 / sqrt(2) to the corner (0, 0);
    # the maxima beside it are where (0, 0) and a chamfer end stand vertically: d = |(100, 95)|.
    mech = Mechanics(np.array(CHAMFERED_SQUARE, dtype=float))
    depth = math.hypot(100, 95) - 195 / math.sqrt(2)  # 0.0453 um
    well = relied_well(mech, [list(range(mech.num_states))])
    assert well["shallowest_depth"] == pytest.approx(depth, rel=1e-9)
    assert well["relative_to_diameter"] == pytest.approx(depth / math.hypot(100, 100), rel=1e-9)  # uncut diagonal
    assert well["shallow"]
    assert "0.045 um deep (0.032 % of the diameter)" in shallow_well_warning(well, "um")


def test_the_rectangle_relies_on_no_shallow_well():
    well = relied_well(Mechanics(np.array(RECT, dtype=float)), [[0, 1, 2, 3]])
    assert well["relative_to_diameter"] == pytest.approx((math.sqrt(10) - 3) / math.sqrt(10), rel=1e-12)
    assert not well["shallow"] and shallow_well_warning(well, "um") is None


def test_spread_walks_through_shallow_neighbours_to_the_first_deep_state():
    mech = Mechanics(np.array(RECT, dtype=float))
    left, right = squeeze_spread(mech, 0.5, mech.num_states)  # the short-edge wells (0.16) are shallow
    assert left.tolist() == [0, 1, 0, 1] and right.tolist() == [0, 1, 0, 1]
    assert squeeze_spread(mech, 0.1, mech.num_states) is None
    with pytest.raises(SqueezeRollError, match="every state's well is shallower"):
        squeeze_spread(mech, 3.0, mech.num_states)


def _closure(mech, H):
    """(m, m) bool: the states a squeeze ending in state s may end in, walked state by state."""
    depth = well_depths(mech)
    m = mech.num_states
    out = np.eye(m, dtype=bool)
    for s in range(m):
        if depth[s] >= H:
            continue
        for step in (-1, 1):
            t = (s + step) % m
            out[s, t] = True
            while depth[t] < H and t != s:
                t = (t + step) % m
                out[s, t] = True
    return out


def brute_shortest(mech, start, H):
    """Operations to first reach a set of two states (one and its pi twin), or None: BFS over all
    2^m sets, each roll map widened by the unreliable wells."""
    m = mech.num_states
    close = _closure(mech, H)
    x = exact_cells(mech, mech.state_F, mech.X_rev).x
    maps = np.unique(mech.roll_state(mech.state_theta[None, :], x[:, None]), axis=0)
    bits = (np.arange(1 << m)[:, None] >> np.arange(m)) & 1
    weight = (1 << np.arange(m)).astype(np.int64)
    close_mask = close.astype(np.int64) @ weight  # bitmask of the states each state may end in

    def mask(states):
        return int(np.bitwise_or.reduce(close_mask[np.asarray(states)]))

    image = np.array([np.bitwise_or.reduce(bits * close_mask[f][None, :], axis=1) for f in maps])
    starts = {(1 << m) - 1}
    if start == "edges":
        xe = exact_cells(mech, mech.edge_F, mech.X_rev).x
        starts |= {mask(mech.roll_state(mech.edge_theta, xi)) for xi in xe}
    depth = bfs_depth(image, starts, m)
    two = [b for b in np.flatnonzero(depth > 0) if bits[b].sum() == 2]
    return min(depth[two]) if two else None


def _parts(count, n_max=7):
    out = []
    for i in range(count):
        n = 3 + i % (n_max - 2)
        mech = Mechanics(make_part(random_polygon(n, seed=31, index=i), units="um").hull)
        depth = np.sort(well_depths(mech)[: mech.num_states // 2])
        if mech.num_states > 12 or len(depth) < 2:
            continue
        k = max(1, len(depth) // 2)  # the k shallowest classes unreliable, the rest not
        out.append((i, mech, 0.5 * float(depth[k - 1] + depth[k])))
    return out


@pytest.mark.parametrize("start", ["any", "edges"])
def test_shortest_length_with_unreliable_wells_matches_brute_force(start):
    tried = reached = 0
    for i, mech, H in _parts(80, n_max=9):
        got = shortest_length(Problem(mech, start=start, min_well_depth=H))
        want = brute_shortest(mech, start, H)
        assert got == want, (i, H)
        tried += 1
        reached += got is not None
    assert tried >= 20 and reached >= 5


def test_unreliable_plan_replays_into_one_class_even_when_every_shallow_well_is_missed():
    checked = 0
    for i, mech, H in _parts(30):
        part = make_part(mech.hull, units="um")
        try:
            plan = make_plan(part, mech=mech, min_well_depth=H)
        except SqueezeRollError:
            continue
        if not plan.reaches_one_class:
            continue
        rep = replay(mech, plan.operations, start_orientations(mech, plan.start), min_well_depth=H)
        assert rep.sets == plan.sets, i
        assert is_one_class(rep.final_states, mech.num_states, 2), i
        # The deterministic replay ends inside the widened final set.
        assert set(replay(mech, plan.operations, start_orientations(mech, plan.start)).final_states) \
            <= set(rep.final_states)
        checked += 1
    assert checked >= 10


def test_cli_rejects_a_negative_well_depth(capsys):
    try:
        code = main(["plan", "models/parts/pentagon_fig6.json", "--min-well-depth", "-1"])
    except SystemExit as exc:  # argparse errors
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2
    assert "--min-well-depth must be a number in [0, 1e+100] part units; given '-1'" in err and "Traceback" not in err



@pytest.mark.parametrize("H", [0.01, 0.06])
def test_a_plan_that_relies_on_a_shallow_well_is_refused_and_the_well_aware_plan_is_certified(H):
    # The Fig. 6 pentagon's state 2 (and its twin 7) has a well 0.0011 um deep.  Its default plan
    # lands there; judged with wells under H as unreliable, that plan neither orients nor keeps
    # its records, while the plan made with --min-well-depth H is certified.
    import dataclasses

    from squeezeroll.models.formats.part_files import load_part
    from squeezeroll.verify.certify import certify
    part = load_part("models/parts/pentagon_fig6.json")
    mech = Mechanics(part.hull)
    reliable = make_plan(part, mech=mech)
    judged = certify(dataclasses.replace(reliable, min_well_depth=H), mech)
    assert not judged.orients.holds and not judged.records.holds and not judged.certified
    aware = certify(make_plan(part, mech=mech, min_well_depth=H), mech)
    assert aware.certified and aware.wells["min_well_depth"] == H
    assert aware.wells["shallowest_depth"] >= H  # the wells it relies on are the deep ones
