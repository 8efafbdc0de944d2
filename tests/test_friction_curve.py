"""verify/friction_curve.py: the least friction against the required jaw-error margin, checked
against exact evaluations at margins the curve's own computation never chose."""
import json
from pathlib import Path

import numpy as np
import pytest

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.formats.part_files import load_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.tools.cli import main
from squeezeroll.models.rollsets import ROUNDING_REL as BRACKET_REL
from squeezeroll.verify.friction_curve import friction_curve
from squeezeroll.verify.part_friction import part_friction

PARTS = Path(__file__).resolve().parents[1] / "models" / "parts"
#: Relative tolerance between the curve's values and an exact evaluation (the same closed form).
TOL_MU = 1e-12
#: Grid margins per part, log-spaced between the resolution and the largest margin.
GRID = 25


def _random(n, index, seed=2002):
    part = make_part(random_polygon(n, seed=seed, index=index), units="um")
    return part, Mechanics(part.hull)


def _cases():
    yield "trapezoid", load_part(PARTS / "trapezoid.json")
    yield "pentagon_fig6", load_part(PARTS / "pentagon_fig6.json")
    for n in (4, 6, 8, 10, 12):
        yield f"random {n}", _random(n, 3)[0]


@pytest.fixture(scope="module", params=[0, 1, 2, 3] + [pytest.param(i, marks=pytest.mark.slow) for i in (4, 5, 6)],
                ids=[c[0] for c in _cases()])
def curve_case(request):
    name, part = list(_cases())[request.param]
    mech = Mechanics(part.hull)
    return part, mech, friction_curve(part, mech)


def _within(value, step_lo, step_hi):
    lo, hi = min(step_lo, step_hi), max(step_lo, step_hi)
    return lo * (1 - TOL_MU) <= value <= hi * (1 + TOL_MU)


def test_every_grid_margin_gets_its_exact_minimum(curve_case):
    part, mech, curve = curve_case
    grid = np.geomspace(curve.resolution, curve.largest_margin, GRID)
    # Breakpoints are bracketed to BRACKET_REL x X_rev: probe just beyond that above each one.
    probes = np.concatenate([grid, [s.margin for s in curve.steps],
                             [s.margin_lo + 2 * BRACKET_REL * mech.X_rev for s in curve.steps[:-1]]])
    for r in probes:
        step = curve.at(r)
        pf = part_friction(part, mech, margin=float(r))
        assert _within(pf.mu_min, step.mu_min_lo, step.mu_min), (r, pf.mu_min, step)
        assert _within(pf.mu_min_shortest, step.mu_min_shortest_lo, step.mu_min_shortest), (r, pf.mu_min_shortest)
        assert pf.shortest_length == step.length
        if step.flat:
            assert pf.mu_min == pytest.approx(step.mu_min, rel=TOL_MU)


def test_the_curve_falls_with_the_margin_and_each_breakpoint_changes_something(curve_case):
    part, mech, curve = curve_case
    steps = curve.steps
    assert steps[0].margin == curve.largest_margin and steps[-1].margin_lo == curve.resolution
    for upper, lower in zip(steps, steps[1:]):
        assert upper.margin_lo == lower.margin > lower.margin_lo
        assert lower.mu_min <= upper.mu_min_lo * (1 + TOL_MU)  # mu*(m) can only fall as m falls
        changed = (not np.isclose(lower.mu_min, upper.mu_min_lo, rtol=TOL_MU, atol=0)
                   or not np.isclose(lower.mu_min_shortest, upper.mu_min_shortest_lo, rtol=TOL_MU, atol=0)
                   or lower.length != upper.length or lower.flat != upper.flat
                   or lower.flat_shortest != upper.flat_shortest)
        assert changed, (upper, lower)


def test_no_plan_keeps_a_margin_beyond_the_largest():
    part, mech = _random(8, 3)
    curve = friction_curve(part, mech)
    with pytest.raises(SqueezeRollError, match="no plan orients the part"):
        part_friction(part, mech, margin=curve.largest_margin * (1 + 1e-9))


def test_trapezoid_curve_reaches_the_infimum_13_over_9():
    # docs/conventions.md: the trapezoid's minimum friction coefficient (start any) is 13/9, the
    # limit as the margin goes to 0: the curve's last step ends at the resolution near it.
    part = load_part(PARTS / "trapezoid.json")
    curve = friction_curve(part, Mechanics(part.hull))
    assert curve.steps[-1].mu_min_lo == pytest.approx(13 / 9, rel=1e-6)


@pytest.mark.slow
def test_friction_curve_command_json_and_csv(tmp_path, capsys):
    out = tmp_path / "curve.csv"
    assert main(["friction", str(PARTS / "pentagon_fig6.json"), "--curve", "--json", "-o", str(out)]) == 0
    data = json.loads(capsys.readouterr().out)
    margins = [s["margin"] for s in data["curve"]]
    assert margins == sorted(margins, reverse=True) and margins[0] == data["largest_margin"]
    for key in ("margin", "mu_min", "mu_min_shortest", "length", "plan"):
        assert all(key in s for s in data["curve"])
    rows = out.read_text().splitlines()
    assert rows[0].startswith("margin,margin_lo,mu_min") and len(rows) == len(margins) + 1


def test_curve_and_margin_together_are_refused(capsys):
    assert main(["friction", str(PARTS / "trapezoid.json"), "--curve", "--margin", "0.1"]) == 2
    assert "--curve covers every margin" in capsys.readouterr().err
