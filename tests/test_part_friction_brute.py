"""verify/part_friction.py against independent truth (docs/conventions.md, "Friction", "Roll sets", "Plans").

1. Monotonicity: at a smaller required jaw-error margin every plan of a larger one stays valid
   (its cells are wider than twice either margin) and each of its rolls moves nearer x = 0 inside the
   same cell (same outcome, a sub-interval of the motion, so no more friction).  Hence ``mu_min``
   can only fall as the margin falls, and once some plan exists it exists at every smaller margin.
2. Brute force: every plan of small parts is enumerated here from the mechanics alone (exact cells
   of ALL states, not the planner's class representatives; no arc table, no beam, no Dijkstra) and
   the shortest length, the least friction among the shortest plans and the least friction overall
   are compared with part_friction's.
"""
from pathlib import Path

import numpy as np
import pytest

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.models.rollsets import exact_cells
from squeezeroll.models.symmetry import MARGIN_RESOLUTION_REL, mechanical_symmetry_order
from squeezeroll.tools.cli import main
from squeezeroll.verify.closed_form import FrictionTable
from squeezeroll.verify.part_friction import part_friction
from shapes import TRAPEZOID

#: Relative tolerance on friction coefficients compared with the brute force (both are the same
#: closed form evaluated at translations that differ by the round-off of merged thresholds).
TOL_MU = 1e-9
#: Absolute slack on "mu_min does not rise as the margin falls".
TOL_MONOTONE = 1e-9
#: Absolute slack on "part_friction's minimum over all lengths is at most the brute force's".
TOL_UPPER = 1e-12
#: Plans are enumerated up to this many operations beyond the shortest.
EXTRA_LENGTH = 2
#: The generator seed of the random parts (the paper's year, as elsewhere in the tests).
SEED = 2002
STARTS = ("any", "edges")

#: Required margins of the monotonicity sweep, as fractions of X_rev: log-spaced from 1e-1 down
#: to the finest margin the mechanics resolve (MARGIN_RESOLUTION_REL; below it part_friction refuses).
SWEEP_FRACTIONS = np.geomspace(1e-1, MARGIN_RESOLUTION_REL, 9)
#: Margins of the brute-force comparison, as fractions of X_rev.
BRUTE_FRACTIONS = (1e-2, 1e-4, 1e-6)

#: 200 random parts, 20 for each n = 3..12; the default run takes every tenth.
SWEEP_PARTS = [(n, SEED, i) for n in range(3, 13) for i in range(20)]
QUICK_SWEEP_PARTS = SWEEP_PARTS[::10]
#: Small random parts per n = 3..6 for the brute force (32 parts).
BRUTE_PER_N = 8

TRAPEZOID_FILE = Path(__file__).resolve().parents[1] / "models" / "parts" / "trapezoid.json"


def _random(n, seed, index):
    part = make_part(random_polygon(n, seed=seed, index=index), units="um")
    return part, Mechanics(part.hull)


def _parts_with_rolls(n, count, seed=SEED):
    """The first ``count`` random n-gons of ``seed`` with at least four states: one with two is
    oriented by the grasp squeeze alone, which leaves the brute force nothing to enumerate."""
    out, index = [], 0
    while len(out) < count:
        if _random(n, seed, index)[1].num_states >= 4:
            out.append((n, seed, index))
        index += 1
    return out


BRUTE_PARTS = [p for n in range(3, 7) for p in _parts_with_rolls(n, BRUTE_PER_N)]


def _part_friction_or_none(part, mech, start, margin):
    """part_friction, or None when it says that no plan orients the part at this margin."""
    try:
        return part_friction(part, mech, start=start, margin=margin)
    except SqueezeRollError as exc:
        assert "no plan orients" in str(exc)
        return None


# --------------------------------------------------------------------------- 1. monotonicity
def _check_monotone(n, seed, index):
    part, mech = _random(n, seed, index)
    for start in STARTS:
        found_at, last_exact = None, None
        for fraction in SWEEP_FRACTIONS:  # falling margins
            pf = _part_friction_or_none(part, mech, start, fraction * mech.X_rev)
            where = f"n={n} seed={seed} index={index} start={start} margin={fraction:.3g} X_rev"
            if pf is None:
                assert found_at is None, f"{where}: no plan, but one exists at {found_at:.3g} X_rev"
                continue
            found_at = fraction if found_at is None else found_at
            if last_exact is not None:  # exact, or refused (a refusal fails _part_friction_or_none)
                assert pf.mu_min <= last_exact + TOL_MONOTONE, f"{where}: mu_min {pf.mu_min} > {last_exact}"
            last_exact = pf.mu_min


@pytest.mark.parametrize("n, seed, index", QUICK_SWEEP_PARTS)
def test_mu_min_does_not_rise_as_the_margin_falls(n, seed, index):
    _check_monotone(n, seed, index)


@pytest.mark.slow
@pytest.mark.parametrize("n, seed, index", SWEEP_PARTS)
def test_mu_min_does_not_rise_as_the_margin_falls_200_parts(n, seed, index):
    _check_monotone(n, seed, index)


# --------------------------------------------------------------------------- 2. brute force
class BruteForce:
    """Every plan of one part at one required margin, enumerated over sets of states.

    ``layers[t]`` maps each set of states (a frozenset of state ids) reached by some plan of exactly
    t operations to the least friction any such plan needs (a plan's need is the largest over its
    rolls, so the least need of a continuation depends on the set only, and keeping the least need
    per (set, length) loses no minimum).
    """

    def __init__(self, mech, start, margin):
        self.mech, self.margin = mech, margin
        self.table = FrictionTable(mech)
        g = mechanical_symmetry_order(mech)
        q = mech.num_states // g
        # The goal (docs/conventions.md, "Plans"): one class of the mechanical symmetry.
        self.goals = {frozenset(range(c, mech.num_states, q)) for c in range(q)}
        self._rolls = {}
        everything = frozenset(range(mech.num_states))
        if start == "any":
            first = {everything: 0.0}  # the grasp squeeze: every orientation to its state
        else:
            # edges: a squeeze, or a first roll from every edge orientation (stable or not).
            first = {everything: 0.0}
            for image, need in self._rolls_from(mech.edge_F):
                _keep_least(first, image, need)
        self.layers = [None, first]
        self.shortest = 1 if self._goal_need(1) is not None else None
        seen = set(first)
        while self.shortest is None or len(self.layers) <= self.shortest + EXTRA_LENGTH:
            nxt = {}
            for s, need in self.layers[-1].items():
                for image, roll_need in self.rolls_from_states(s):
                    _keep_least(nxt, image, max(need, roll_need))
            self.layers.append(nxt)
            t = len(self.layers) - 1
            if self.shortest is None:
                if self._goal_need(t) is not None:
                    self.shortest = t
                elif set(nxt) <= seen:  # closed: no new set, so no goal is ever reached
                    break
                seen |= set(nxt)

    def _rolls_from(self, X):
        """(image, need) of every usable roll from positions X (F coordinates), by docs/conventions.md:
        one roll per cell of the thresholds of X within [-X_rev, X_rev] (identity cell left out),
        at the cell's inner end plus the margin; a cell narrower than twice the margin is unusable."""
        mech, m = self.mech, self.margin
        cells = exact_cells(mech, X, mech.X_rev)
        lo, hi = cells.lo, cells.hi
        x = np.where(lo >= 0, lo + m, hi - m)
        usable = (hi - lo >= 2 * m) & (np.abs(x) <= mech.X_rev)
        x = x[usable]
        images = np.mod(mech.basin(X[None, :] + x[:, None]), mech.num_states)  # (cells, positions)
        needs = self.table.need(X, x).max(axis=1)  # row c: the roll by x[c] from every position
        return [(frozenset(row.tolist()), float(need)) for row, need in zip(images, needs)]

    def rolls_from_states(self, states):
        if states not in self._rolls:
            self._rolls[states] = self._rolls_from(self.mech.state_F[sorted(states)])
        return self._rolls[states]

    def _goal_need(self, t):
        """Least need of the plans of exactly t operations that end in the goal, or None."""
        needs = [need for s, need in self.layers[t].items() if s in self.goals]
        return min(needs) if needs else None

    @property
    def least_need_shortest(self):
        return self._goal_need(self.shortest)

    @property
    def least_need(self):
        """Least need over every enumerated plan (lengths up to shortest + EXTRA_LENGTH)."""
        needs = [self._goal_need(t) for t in range(1, len(self.layers))]
        return min(v for v in needs if v is not None)


def _keep_least(layer, s, need):
    if s not in layer or need < layer[s]:
        layer[s] = need


def _check_against_brute(part, mech, start, fraction, where):
    margin = fraction * mech.X_rev
    brute = BruteForce(mech, start, margin)
    pf = _part_friction_or_none(part, mech, start, margin)
    if brute.shortest is None:
        assert pf is None, f"{where}: the brute force reaches no goal, part_friction found {pf.plan.paper_notation()}"
        return
    assert pf is not None, f"{where}: part_friction found no plan; the brute force one of length {brute.shortest}"
    assert pf.shortest_plan.tie_break_exact, f"{where}: the shortest plan's tie-breaks are not proven (beam)"
    # (a) the shortest length.
    assert pf.shortest_plan.length == brute.shortest, where
    # (b) the least friction among the shortest plans.
    assert pf.mu_min_shortest == pytest.approx(brute.least_need_shortest, rel=TOL_MU), where
    # (c) the least friction over all lengths: part_friction's covers every length, the brute
    # force's those up to shortest + EXTRA_LENGTH, so it is an upper bound -- and equal once the
    # plan attaining part_friction's minimum is no longer than that.
    assert pf.mu_min <= brute.least_need + TOL_UPPER, where
    if pf.plan.length <= brute.shortest + EXTRA_LENGTH:
        assert pf.mu_min == pytest.approx(brute.least_need, rel=TOL_MU), where


@pytest.mark.parametrize("fraction", BRUTE_FRACTIONS)
@pytest.mark.parametrize("start", STARTS)
@pytest.mark.parametrize("n, seed, index", BRUTE_PARTS)
def test_small_random_parts_match_the_brute_force(n, seed, index, start, fraction):
    part, mech = _random(n, seed, index)
    _check_against_brute(part, mech, start, fraction,
                         f"n={n} seed={seed} index={index} start={start} margin={fraction:g} X_rev")


@pytest.mark.parametrize("fraction", BRUTE_FRACTIONS)
@pytest.mark.parametrize("start", STARTS)
def test_trapezoid_matches_the_brute_force(start, fraction):
    part = make_part(np.array(TRAPEZOID, dtype=float), units="um")
    _check_against_brute(part, Mechanics(part.hull), start, fraction, f"trapezoid start={start} margin={fraction:g} X_rev")


def test_brute_force_finds_the_trapezoid_minimum():
    # docs/conventions.md, worked examples: 13/9 for start any (cot(beta) = 26/18 when the upper contact
    # switches to vertex (4, 2)); the shortest plan is the grasp squeeze and one roll.  At a small
    # margin the minimum is approached from above by the inner placement.
    part = make_part(np.array(TRAPEZOID, dtype=float), units="um")
    mech = Mechanics(part.hull)
    brute = BruteForce(mech, "any", 1e-6 * mech.X_rev)
    assert brute.shortest == 2
    assert brute.least_need == pytest.approx(13 / 9, rel=1e-4)
    assert brute.least_need >= 13 / 9 - TOL_UPPER


# --------------------------------------------------------------------------- CLI
def test_cli_refuses_a_margin_below_the_resolution(capsys):
    # 1e-15 um is far below MARGIN_RESOLUTION_REL x X_rev (about 5e-8 um for the trapezoid): bad input.
    assert main(["friction", str(TRAPEZOID_FILE), "--margin", "1e-15"]) == 2
    assert "below what the mechanics resolve" in capsys.readouterr().err
