"""verify/part_friction.py: the minimum friction coefficient of a part at a required jaw-error
margin is exact down to the mechanics' resolution, and refused below it."""
import pytest

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.models.symmetry import MARGIN_RESOLUTION_REL
from squeezeroll.verify.part_friction import part_friction

TOL_MU = 1e-9


def _part(n, seed, index):
    part = make_part(random_polygon(n, seed=seed, index=index), units="um")
    return part, Mechanics(part.hull)


@pytest.mark.parametrize("n, index, mu_min, mu_min_shortest", [
    (15, 2, 0.4967732475910095, 0.4967732475910095),
    (15, 6, 0.4724, 0.4724),
])
def test_these_parts_keep_their_minimum_at_small_margins(n, index, mu_min, mu_min_shortest):
    # A cell's margin recomputed from its placed x would lose the 1e-12 relative slack to round-off:
    # at 1e-5 X_rev these parts would report 0.5673 and 0.6089, above the value at 1e-4.
    part, mech = _part(n, 2002, index)
    for fraction in (1e-4, 1e-5, 1e-6, 1e-7, 1e-8):
        pf = part_friction(part, mech, margin=fraction * mech.X_rev)
        assert pf.mu_min == pytest.approx(mu_min, abs=1e-4)
        assert pf.mu_min_shortest == pytest.approx(mu_min_shortest, abs=1e-4)


def test_decagon_shortest_minimum_falls_to_its_exact_value():
    # random_polygon(10, 2002, 16): 1.1594 at 1e-5 X_rev before the fix; the exact value there is 0.8305.
    part, mech = _part(10, 2002, 16)
    values = [part_friction(part, mech, margin=f * mech.X_rev).mu_min_shortest for f in (1e-3, 1e-4, 1e-5, 1e-6)]
    assert values[2] == pytest.approx(0.8305, abs=1e-4)
    assert all(a >= b - TOL_MU for a, b in zip(values, values[1:]))


def test_margins_below_the_resolution_are_refused():
    part, mech = _part(8, 2002, 3)
    with pytest.raises(SqueezeRollError, match="below what the mechanics resolve"):
        part_friction(part, mech, margin=0.5 * MARGIN_RESOLUTION_REL * mech.X_rev)
    part_friction(part, mech, margin=MARGIN_RESOLUTION_REL * mech.X_rev)  # at the resolution: fine


def test_a_search_stopped_by_its_limit_is_refused_not_reported(monkeypatch):
    import functools
    import importlib

    from squeezeroll.planner import bottleneck
    module = importlib.import_module("squeezeroll.verify.part_friction")  # the module, not the function

    monkeypatch.setattr(module, "least_bottleneck", functools.partial(bottleneck.least_bottleneck, max_sets=0))
    part, mech = _part(12, 2002, 1)
    with pytest.raises(SqueezeRollError, match="stopped after its limit of sets; the minimum is at least"):
        part_friction(part, mech)


def test_the_shortest_minimum_is_attained_by_a_shortest_plan_and_never_below_the_any_length_one():
    for index in range(10):
        part, mech = _part(9, 2002, index)
        pf = part_friction(part, mech)
        assert pf.shortest_plan.length == pf.shortest_length <= pf.plan.length
        assert pf.mu_min <= pf.mu_min_shortest + TOL_MU
