"""trajectories/profiles.py: rest-to-rest jaw profiles under speed, acceleration and jerk limits."""
import math

import numpy as np
import pytest

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.trajectories.profiles import MINJERK_PEAK_A, MINJERK_PEAK_J, MINJERK_PEAK_V, make_profile

V, A, J = 1.0, 2.0, 20.0
#: Relative tolerance of closed-form durations and peaks.
TOL = 1e-12


def test_long_scurve_move_reaches_every_limit_and_takes_the_textbook_time():
    # D = 5 >> v^2/a: cruise at v; accelerating takes v/a + a/j, so T = D/v + v/a + a/j = 5 + 0.5 + 0.1.
    dut = make_profile("scurve", 5.0, V, A, J)
    assert dut.duration == pytest.approx(5.6, rel=TOL)
    v, a, j = dut.peaks()
    assert v == pytest.approx(V, rel=1e-9) and a == pytest.approx(A, rel=1e-9) and j == pytest.approx(J, rel=TOL)
    p, vel, acc, _ = dut.evaluate([0.0, dut.duration, dut.duration + 1.0])
    assert p.tolist() == pytest.approx([0.0, 5.0, 5.0], abs=1e-12)
    assert np.abs(vel).max() < 1e-12 and np.abs(acc).max() < 1e-12  # at rest at both ends


def test_short_scurve_move_is_jerk_limited():
    # D small: neither a nor v is reached; four jerk segments of time Tj with D = 2 j Tj^3, T = 4 Tj.
    D = 0.01
    dut = make_profile("scurve", D, V, A, J)
    Tj = (D / (2 * J)) ** (1 / 3)
    assert dut.duration == pytest.approx(4 * Tj, rel=1e-12)
    v, a, j = dut.peaks()
    assert a == pytest.approx(J * Tj, rel=1e-9) and a < A and v < V


def test_minjerk_duration_is_set_by_the_binding_limit():
    # Long move: the speed binds, T = 1.875 D / v; its peaks are the closed-form ones of the quintic.
    dut = make_profile("minjerk", 5.0, V, A, J)
    assert dut.duration == pytest.approx(MINJERK_PEAK_V * 5.0 / V, rel=TOL)
    assert dut.peaks()[0] == pytest.approx(V, rel=TOL)
    # Short move: the jerk binds, T = (60 D / j)^(1/3).
    short = make_profile("minjerk", 0.01, V, A, J)
    assert short.duration == pytest.approx((MINJERK_PEAK_J * 0.01 / J) ** (1 / 3), rel=TOL)


@pytest.mark.parametrize("kind", ["scurve", "minjerk"])
@pytest.mark.parametrize("D", [-2.0, 0.3, 7.0])
def test_profiles_respect_the_limits_and_their_derivatives_agree(kind, D):
    dut = make_profile(kind, D, V, A, J)
    t = np.linspace(0.0, dut.duration, 20001)
    p, v, a, j = dut.evaluate(t)
    h = t[1] - t[0]
    # Finite differences of the position and velocity match the returned derivatives.
    assert np.allclose(np.gradient(p, h)[1:-1], v[1:-1], atol=1e-3 * V)
    assert np.allclose(np.gradient(v, h)[2:-2], a[2:-2], atol=5e-3 * A)
    assert np.abs(v).max() <= V * (1 + 1e-9) and np.abs(a).max() <= A * (1 + 1e-9)
    assert np.abs(j).max() <= J * (1 + 1e-9)
    assert p[-1] == pytest.approx(D, abs=1e-12) and np.sign(v[len(v) // 2]) == np.sign(D)


def test_scurve_is_faster_than_minjerk_under_the_same_limits():
    # The S-curve is time-optimal: for a speed-bound move the quintic needs 1.875 D/v against ~D/v.
    for D in (0.01, 0.3, 5.0):
        assert make_profile("scurve", D, V, A, J).duration < make_profile("minjerk", D, V, A, J).duration


def test_zero_move_has_no_duration():
    dut = make_profile("scurve", 0.0, V, A, J)
    assert dut.duration == 0.0 and dut.peaks() == (0.0, 0.0, 0.0)


@pytest.mark.parametrize("args, message", [
    (("trapezoid", 1.0, V, A, J), r"'kind' must be one of scurve, minjerk; given 'trapezoid'"),
    (("scurve", 1.0, -1.0, A, J), r"'vmax' must be a positive number; given -1.0"),
    (("minjerk", 1.0, V, A, math.inf), r"'jmax' must be a positive number; given inf"),
])
def test_bad_profile_requests_are_rejected(args, message):
    with pytest.raises(SqueezeRollError, match=message):
        make_profile(*args)


def test_minjerk_peak_constants_are_those_of_the_quintic():
    s = np.linspace(0, 1, 200001)
    v = 30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4
    a = 60 * s - 180 * s ** 2 + 120 * s ** 3
    assert v.max() == pytest.approx(MINJERK_PEAK_V, rel=1e-9)
    assert np.abs(a).max() == pytest.approx(MINJERK_PEAK_A, rel=1e-8)
