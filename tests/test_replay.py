"""planner/replay.py against a start-by-start walk through the kinematics (Mechanics alone)."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.random_part import random_polygon
from squeezeroll.models.rollsets import margin_to_thresholds
from squeezeroll.planner.operations import Roll, Squeeze
from squeezeroll.planner.replay import replay, start_orientations


def walk(mech, operations, theta0):
    """(P, ops) states and per-operation margins, every start carried alone by F, F^-1 and squeeze."""
    theta = np.asarray(theta0, dtype=float)
    after, margins = [], []
    for op in operations:
        if op.kind == "squeeze":
            s = mech.squeeze(theta)
            margins.append(None)
        else:
            margins.append(min(float(margin_to_thresholds(mech, [mech.F(t)], [op.x])[0]) for t in theta))
            s = np.array([int(mech.squeeze(mech.roll_theta(t, op.x))) for t in theta])
        after.append(s)
        theta = mech.state_theta[s]
    return np.stack(after, axis=1), margins


@settings(max_examples=25, deadline=None)
@given(n=st.integers(3, 9), index=st.integers(0, 10_000), start=st.sampled_from(["any", "edges"]),
       xs=st.lists(st.one_of(st.none(), st.floats(-3.0, 3.0)), min_size=1, max_size=8))
def test_replay_is_every_start_walked_alone(n, index, start, xs):
    mech = Mechanics(random_polygon(n, seed=3, index=index))
    # rolls by fractions of X_rev (None: a squeeze), so that they cross several maxima
    ops = [Squeeze() if x is None else Roll(x=x * mech.X_rev / 4) for x in xs]
    theta0 = start_orientations(mech, start, samples=64)
    dut = replay(mech, ops, theta0)
    want, margins = walk(mech, ops, theta0)
    np.testing.assert_array_equal(dut.state_after, want)
    np.testing.assert_array_equal(dut.final_state, want[:, -1])
    assert dut.sets == [sorted(set(col.tolist())) for col in want.T]
    assert [m is None for m in dut.margins] == [m is None for m in margins]
    assert [m for m in dut.margins if m is not None] == pytest.approx([m for m in margins if m is not None],
                                                                      rel=1e-12, abs=1e-12)


def test_replay_without_operations_has_no_sets():
    mech = Mechanics(np.array([[0, 0], [3, 0], [3, 1], [0, 1]], dtype=float))
    dut = replay(mech, [], mech.state_theta)
    assert dut.sets == [] and dut.state_after.shape == (4, 0) and dut.final_state is None
    assert dut.final_states == [0, 1, 2, 3]
