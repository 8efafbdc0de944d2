"""models/mechanics.py: jaw distance, states, F, roll, squeeze and thresholds.

Truth used here:
- the worked examples of docs/conventions.md (rectangle 3 x 1 and the trapezoid), values derived in
  comments where they are closed form;
- brute force on the actual polygon: d as max y - min y of the explicitly rotated vertices; a
  roll integrated in small steps that rotate the polygon about its current lower contact by
  dtheta = dx / d; a squeeze as steepest descent of d on a fine grid; thresholds as quadrature
  of d up to each maximum of d;
- Cauchy's formula (integral of d over 2 pi = 2 x perimeter) and the pi periodicity of d.
"""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.integrate import quad

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon
from shapes import RECT, TRAPEZOID

#: Closed-form values (round-off only).
TOL = 1e-9
#: Values printed with six decimals in docs/conventions.md.
TOL_PRINTED = 5e-7
#: Brute-force roll integrator: midpoint steps of at most BRUTE_DTHETA rad; its global error
#: is O(BRUTE_DTHETA^2) (measured <= 2e-5 rad on random parts), so allow about 6 x dtheta^2.
BRUTE_DTHETA = 4e-3
TOL_BRUTE_ROLL = 1e-4
#: Grid for the brute-force squeeze (rad per step = 2 pi / GRID).
GRID = 2 ** 17
#: Quadrature of d (scipy quad with the kinks as break points), relative to X_rev.
TOL_QUAD = 1e-8



def mech_of(vertices):
    return Mechanics(make_part(vertices, units="um").hull)


def random_mech(n, index, seed=0):
    hull = make_part(random_polygon(n, seed, index), units="um").hull
    return hull, Mechanics(hull)


@pytest.fixture(scope="module")
def rect():
    return mech_of(RECT)


@pytest.fixture(scope="module")
def trap():
    return mech_of(TRAPEZOID)


# ------------------------------------------------------------------ brute force helpers
def rot(theta):
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def d_explicit(hull, theta):
    """max y - min y of the hull rotated by theta (any shape of theta)."""
    theta = np.asarray(theta, dtype=float)
    y = np.sin(theta)[..., None] * hull[:, 0] + np.cos(theta)[..., None] * hull[:, 1]
    return y.max(axis=-1) - y.min(axis=-1)


def edge_orientation_angles(hull):
    """Angles in [0, 2 pi) at which an edge lies flat on the lower (-phi) or upper (pi - phi) jaw."""
    e = np.roll(hull, -1, axis=0) - hull
    phi = np.arctan2(e[:, 1], e[:, 0])
    t = np.mod(np.concatenate([-phi, math.pi - phi]), 2 * math.pi)
    t[t > 2 * math.pi - 1e-12] = 0.0
    return np.unique(np.round(t, 12))


def _rotate_about_lower_contact(P, dth):
    """Rotate the jaw-frame polygon P by dth about its lower contact; the lower jaw follows (min y = 0).
    At a tie (an edge flat on the lower jaw) a CCW roll pivots on the leftmost vertex, a CW roll on
    the rightmost (the other one would sink into the jaw)."""
    y = P[:, 1]
    low = np.flatnonzero(y <= y.min() + 1e-12 * np.ptp(P))
    pivot = P[low[np.argmin(math.copysign(1.0, dth) * P[low, 0])]]
    Q = (P - pivot) @ rot(dth).T + pivot
    return Q - [0.0, Q[:, 1].min()]


def brute_roll(hull, theta0, x, dth_max=BRUTE_DTHETA):
    """Final orientation (lifted) after rolling the actual polygon by x in small steps (dtheta = dx / d)."""
    P = np.asarray(hull, float) @ rot(theta0).T
    theta, left, sgn = float(theta0), abs(float(x)), math.copysign(1.0, x)
    while left > 0:
        d0 = np.ptp(P[:, 1])
        dx = min(left, dth_max * d0)
        d_mid = np.ptp(_rotate_about_lower_contact(P, sgn * 0.5 * dx / d0)[:, 1])  # midpoint rule
        dth = sgn * dx / d_mid
        P = _rotate_about_lower_contact(P, dth)
        theta += dth
        left -= dx
    return theta


class GridDescent:
    """Steepest descent of d on a fine grid (pointer jumping); no use of Mechanics."""

    def __init__(self, hull, n=GRID):
        self.h = 2 * math.pi / n
        self.n = n
        d = d_explicit(hull, np.arange(n) * self.h)
        left, right = np.roll(d, 1), np.roll(d, -1)
        i = np.arange(n)
        nxt = np.where((left < d) & (left <= right), i - 1, np.where(right < d, i + 1, i)) % n
        for _ in range(int(math.log2(n)) + 2):
            nxt = nxt[nxt]
        self.sink = nxt
        self.maxima = np.flatnonzero((d > left) & (d >= right)) * self.h

    def near_maximum(self, theta, gap=1e-3):
        diff = np.mod(np.asarray(theta)[..., None] - self.maxima + math.pi, 2 * math.pi) - math.pi
        return (np.abs(diff) < gap).any(axis=-1)

    def squeeze_angle(self, theta):
        idx = np.round(np.mod(theta, 2 * math.pi) / self.h).astype(int) % self.n
        return self.sink[idx] * self.h


def circular_gap(a, b):
    return np.abs(np.mod(np.asarray(a) - np.asarray(b) + math.pi, 2 * math.pi) - math.pi)


def quad_d(hull, a, b):
    """Integral of the explicit d from a to b (kinks at the edge orientations as break points)."""
    E = edge_orientation_angles(hull)
    lo, hi = min(a, b), max(a, b)
    k = np.arange(math.floor(lo / (2 * math.pi)) - 1, math.ceil(hi / (2 * math.pi)) + 1)
    pts = (E[None, :] + 2 * math.pi * k[:, None]).ravel()
    pts = pts[(pts > lo) & (pts < hi)]
    val = quad(lambda t: float(d_explicit(hull, t)), lo, hi, points=pts if len(pts) else None,
               limit=400, epsabs=1e-13, epsrel=1e-12)[0]
    return val if b >= a else -val


def refine_maximum(hull, t0, h):
    """Ternary search of the explicit d in [t0 - h, t0 + h] (smooth there: inside one phase)."""
    a, b = t0 - 2 * h, t0 + 2 * h
    for _ in range(100):
        m1, m2 = a + (b - a) / 3, b - (b - a) / 3
        if d_explicit(hull, m1) < d_explicit(hull, m2):
            a = m1
        else:
            b = m2
    return 0.5 * (a + b)


# ------------------------------------------------------------------ worked example: 3 x 1 rectangle
def test_rectangle_has_four_states_at_quarter_turns(rect):
    np.testing.assert_allclose(rect.state_theta, [0, math.pi / 2, math.pi, 3 * math.pi / 2], atol=TOL)
    assert rect.num_states == 4


def test_rectangle_states_are_labelled_by_the_edge_on_the_lower_jaw(rect):
    # Parallel edges lie flat on both jaws at once: one state each, labelled by the lower edge.
    # At theta = pi/2 edge 3 ((0,1) -> (0,0), direction -y) turns to +x: it is the lower edge.
    assert rect.state_label == [(0, 0), (3, 0), (2, 0), (1, 0)]
    assert len(rect.edge_theta) == 4


def test_rectangle_x_rev_is_16(rect):
    # 2 x perimeter = 2 x 8.
    assert rect.X_rev == pytest.approx(16.0, abs=TOL)


def test_rectangle_thresholds_from_the_state_at_0(rect):
    # Maxima of d are where a diagonal stands vertical; the first lies F = sqrt(10) cos(atan(1/3)) = 3 ahead.
    np.testing.assert_allclose(rect.thresholds(0.0, 0.0, 20.0), [3, 5, 11, 13, 19], atol=TOL)
    np.testing.assert_allclose(rect.thresholds(0.0, -14.0, 0.0), [-13, -11, -5, -3], atol=TOL)


def test_rectangle_thresholds_from_the_state_at_half_pi(rect):
    np.testing.assert_allclose(rect.thresholds(math.pi / 2, 0.0, 18.0), [1, 7, 9, 15, 17], atol=TOL)


def test_rectangle_roll_by_2_turns_by_arccos_0_6(rect):
    # Lower contact (0,0), upper (3,1): l = sqrt(10), cos(beta) = 3/sqrt(10); cos(beta + alpha) =
    # (3 - 2)/sqrt(10) gives beta + alpha = atan(3), alpha = atan(3) - atan(1/3) = arccos(0.6).
    assert float(rect.roll_theta(0.0, 2.0)) == pytest.approx(math.acos(0.6), abs=TOL)
    assert float(rect.roll_theta(0.0, 2.0)) == pytest.approx(0.927295, abs=TOL_PRINTED)


def test_rectangle_roll_from_long_edge_starts_at_contact_line_angle_atan_third(rect):
    # The friction need cot(beta) = 3 comes from beta = atan(1/3) at the start of the roll.
    L, U = rect.contact_points(0.0, +1)
    assert (int(L), int(U)) == (0, 2)
    assert 1.0 / math.tan(rect.beta_start[0]) == pytest.approx(3.0, abs=TOL)


def test_rectangle_contact_points_depend_on_roll_direction(rect):
    # Rolling CW from theta = 0 pivots on (3,0) = v1 with (0,1) = v3 on top.
    L, U = rect.contact_points(0.0, -1)
    assert (int(L), int(U)) == (1, 3)


def test_rectangle_brute_force_roll_agrees_with_worked_example():
    assert brute_roll(np.array(RECT, float), 0.0, 2.0) == pytest.approx(math.acos(0.6), abs=TOL_BRUTE_ROLL)


# ------------------------------------------------------------------ worked example: trapezoid
TRAP_EDGE_ORIENTATIONS = [0, 0.141897, 1.107149, 1.768192, math.pi, 3.283490, 4.248741, 4.909785]


def test_trapezoid_has_eight_edge_orientations(trap):
    np.testing.assert_allclose(trap.edge_theta, TRAP_EDGE_ORIENTATIONS, atol=TOL_PRINTED)
    # Exactly -phi_e and pi - phi_e of its four edges.
    np.testing.assert_allclose(trap.edge_theta, edge_orientation_angles(np.array(TRAPEZOID, float)), atol=TOL)


def test_trapezoid_has_four_states(trap):
    np.testing.assert_allclose(trap.state_theta, [0, 1.768192, math.pi, 4.909785], atol=TOL_PRINTED)
    assert trap.state_label == [(0, 0), (3, 0), (0, 1), (3, 1)]


def test_trapezoid_x_rev_is_twice_the_perimeter(trap):
    perimeter = 5 + math.sqrt(5) + math.sqrt(12.5) + math.sqrt(6.5)
    assert trap.X_rev == pytest.approx(2 * perimeter, abs=TOL)
    assert trap.X_rev == pytest.approx(26.642223, abs=TOL_PRINTED)


@pytest.mark.parametrize("theta, positive, negative", [
    (0.0, [6.271602, 8.821112], [-4.5, -7.04951]),
    (1.768192, [1.568929, 12.340531], [-0.980581, -11.752183]),
    (1.107149, [2.236068, 4.785578], []),
    (0.141897, [5.913023], []),
])
def test_trapezoid_thresholds(trap, theta, positive, negative):
    # Use the exact edge orientation nearest to the printed angle.
    t = float(trap.edge_theta[np.argmin(circular_gap(trap.edge_theta, theta))])
    pos = trap.thresholds(t, 0.0, trap.X_rev)
    neg = trap.thresholds(t, -trap.X_rev, 0.0)[::-1]
    np.testing.assert_allclose(pos[:len(positive)], positive, atol=TOL_PRINTED)
    np.testing.assert_allclose(neg[:len(negative)], negative, atol=TOL_PRINTED)


def test_trapezoid_closed_form_thresholds(trap):
    # From the unstable [2, 1] at atan(2): sqrt(5) (edge 1's length) to the first maximum, and a
    # further |edge 3| = sqrt(6.5) to the next.
    t = float(trap.edge_theta[2])
    np.testing.assert_allclose(trap.thresholds(t, 0.0, 5.0), [math.sqrt(5), math.sqrt(5) + math.sqrt(6.5)], atol=TOL)
    # From the state at 0 backwards: -4.5.
    assert trap.thresholds(0.0, -5.0, 0.0)[-1] == pytest.approx(-4.5, abs=TOL)


# ------------------------------------------------------------------ d and F
@settings(max_examples=30, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000))
def test_jaw_distance_equals_width_of_rotated_hull(n, index):
    hull, mech = random_mech(n, index)
    theta = np.random.default_rng(index).uniform(-10, 10, 200)
    np.testing.assert_allclose(mech.jaw_distance(theta), d_explicit(hull, theta), rtol=0,
                               atol=TOL * mech.perimeter)


@settings(max_examples=20, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000))
def test_jaw_distance_has_period_pi(n, index):
    _, mech = random_mech(n, index)
    theta = np.random.default_rng(index).uniform(0, 2 * math.pi, 200)
    np.testing.assert_allclose(mech.jaw_distance(theta + math.pi), mech.jaw_distance(theta), rtol=0,
                               atol=TOL * mech.perimeter)


@settings(max_examples=30, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000))
def test_x_rev_is_twice_the_perimeter(n, index):
    hull, mech = random_mech(n, index)
    perimeter = float(np.linalg.norm(np.roll(hull, -1, axis=0) - hull, axis=1).sum())
    assert mech.X_rev == pytest.approx(2 * perimeter, rel=TOL)
    # and it is the integral of the explicit d over a full turn (Cauchy)
    assert quad_d(hull, 0.0, 2 * math.pi) == pytest.approx(2 * perimeter, rel=TOL_QUAD)


@settings(max_examples=15, deadline=None)
@given(n=st.integers(3, 10), index=st.integers(0, 100_000))
def test_F_is_the_integral_of_d_from_0(n, index):
    hull, mech = random_mech(n, index)
    assert float(mech.F(0.0)) == pytest.approx(0.0, abs=TOL * mech.X_rev)
    for theta in np.random.default_rng(index).uniform(-7, 13, 4):
        assert float(mech.F(theta)) == pytest.approx(quad_d(hull, 0.0, theta), abs=TOL_QUAD * mech.X_rev)


@settings(max_examples=20, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000))
def test_F_is_strictly_increasing_and_lifted(n, index):
    _, mech = random_mech(n, index)
    theta = np.linspace(-2 * math.pi, 4 * math.pi, 20001)
    assert (np.diff(mech.F(theta)) > 0).all()
    np.testing.assert_allclose(mech.F(theta + 2 * math.pi), mech.F(theta) + mech.X_rev, rtol=0, atol=TOL * mech.X_rev)


@settings(max_examples=20, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000))
def test_F_inverse_inverts_F(n, index):
    _, mech = random_mech(n, index)
    theta = np.random.default_rng(index).uniform(-10, 10, 300)
    theta = np.concatenate([theta, mech.edge_theta, mech.edge_theta + 2 * math.pi])
    np.testing.assert_allclose(mech.F_inverse(mech.F(theta)), theta, rtol=0, atol=1e-8)


# ------------------------------------------------------------------ states
@settings(max_examples=30, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000))
def test_states_are_the_strict_local_minima_of_explicit_d(n, index):
    hull, mech = random_mech(n, index)
    E = edge_orientation_angles(hull)
    eps = 1e-6
    d0, dm, dp = d_explicit(hull, E), d_explicit(hull, E - eps), d_explicit(hull, E + eps)
    stable = E[(dm > d0) & (dp > d0)]
    np.testing.assert_allclose(mech.state_theta, stable, atol=TOL)
    np.testing.assert_allclose(mech.edge_theta, E, atol=TOL)


@settings(max_examples=20, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000))
def test_every_state_has_its_pi_twin(n, index):
    _, mech = random_mech(n, index)
    m = mech.num_states
    np.testing.assert_allclose(np.mod(mech.state_theta[np.arange(m) + m // 2 - m * (np.arange(m) >= m // 2)]
                                      - mech.state_theta, 2 * math.pi), math.pi, atol=TOL)


def test_edge_orientation_with_vertical_contact_line_is_not_a_state():
    # Right triangle: with leg 0 flat, the top vertex (0,1) stands right above (0,0), so d decreases
    # one way and increases the other: neither a minimum nor a maximum.  Only the hypotenuse states.
    mech = mech_of([[0, 0], [1, 0], [0, 1]])
    assert mech.num_states == 2
    hyp = 3 * math.pi / 4  # the hypotenuse (1,0)->(0,1) at angle 3 pi / 4 lies flat at -3pi/4 mod 2pi
    np.testing.assert_allclose(sorted(mech.state_theta), sorted([2 * math.pi - hyp, math.pi - hyp]), atol=TOL)
    assert int(mech.squeeze(0.0)) == int(mech.squeeze(0.3))  # the squeeze moves it on, CCW


def test_edge_orientation_with_vertical_contact_line_is_not_a_state_after_any_rotation():
    # Same right triangle, rotated: the vertical contact line is vertical only up to rounding.
    for angle in np.random.default_rng(3).uniform(0, 2 * math.pi, 10):
        mech = mech_of((np.array([[0, 0], [1, 0], [0, 1]], float) @ rot(angle).T).tolist())
        assert mech.num_states == 2


# ------------------------------------------------------------------ roll
@pytest.mark.parametrize("index", range(8))
def test_roll_agrees_with_brute_force_integration(index):
    hull, mech = random_mech(3 + index, index, seed=5)
    rng = np.random.default_rng(index)
    for _ in range(2):
        theta0, x = rng.uniform(0, 2 * math.pi), rng.uniform(-1, 1) * mech.X_rev
        assert float(mech.roll_theta(theta0, x)) == pytest.approx(brute_roll(hull, theta0, x), abs=TOL_BRUTE_ROLL)


@pytest.mark.parametrize("index", range(4))
def test_roll_from_an_edge_orientation_agrees_with_brute_force(index):
    # At an edge orientation the contacts are those just past it in the roll direction.
    hull, mech = random_mech(4 + index, index, seed=6)
    rng = np.random.default_rng(100 + index)
    for k in rng.choice(len(mech.edge_theta), 2, replace=False):
        for sign in (+1, -1):
            x = sign * rng.uniform(0.05, 0.5) * mech.X_rev
            theta0 = float(mech.edge_theta[k])
            assert float(mech.roll_theta(theta0, x)) == pytest.approx(brute_roll(hull, theta0, x),
                                                                      abs=TOL_BRUTE_ROLL)


@settings(max_examples=40, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000), u=st.floats(0.01, 0.99), v=st.floats(0.0, 1.0))
def test_single_phase_roll_matches_the_paper_formula(n, index, u, v):
    hull, mech = random_mech(n, index)
    E = edge_orientation_angles(hull)
    k = int(v * len(E)) % len(E)
    a, b = E[k], (E[k + 1] if k + 1 < len(E) else E[0] + 2 * math.pi)
    theta0 = a + 0.3 * (b - a) * u  # inside one phase
    P = hull @ rot(theta0).T
    L, U = P[np.argmin(P[:, 1])], P[np.argmax(P[:, 1])]
    w = U - L
    l, beta = float(np.hypot(*w)), math.atan2(w[1], w[0])
    # a translation that stays in this phase: turns by at most the rest of it
    alpha_target = (b - theta0) * u
    x = l * (math.cos(beta) - math.cos(beta + alpha_target))
    alpha = math.acos(math.cos(beta) - x / l) - beta
    assert alpha == pytest.approx(alpha_target, abs=1e-7)
    assert float(mech.roll_theta(theta0, x)) - theta0 == pytest.approx(alpha, abs=1e-7)


@settings(max_examples=30, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000))
def test_translation_inverts_roll(n, index):
    _, mech = random_mech(n, index)
    rng = np.random.default_rng(index)
    theta0 = rng.uniform(-5, 5, 100)
    x = rng.uniform(-2, 2, 100) * mech.X_rev
    np.testing.assert_allclose(mech.translation(theta0, mech.roll_theta(theta0, x)), x, rtol=0,
                               atol=TOL * mech.X_rev)


@settings(max_examples=30, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000))
def test_roll_periodicity_full_and_half_translation(n, index):
    _, mech = random_mech(n, index)
    rng = np.random.default_rng(index)
    theta0, x = rng.uniform(0, 2 * math.pi, 100), rng.uniform(-1, 1, 100) * mech.X_rev
    m = mech.num_states
    # A full X_rev turns the part once more; half of it turns it by pi (d has period pi).
    np.testing.assert_allclose(mech.roll_theta(theta0, x + mech.X_rev), mech.roll_theta(theta0, x) + 2 * math.pi,
                               atol=1e-8)
    np.testing.assert_allclose(mech.roll_theta(theta0, x + mech.X_rev / 2), mech.roll_theta(theta0, x) + math.pi,
                               atol=1e-8)
    assert (mech.roll_state(theta0, x + mech.X_rev) == mech.roll_state(theta0, x)).all()
    assert (mech.roll_state(theta0, x + mech.X_rev / 2) == (mech.roll_state(theta0, x) + m // 2) % m).all()


@settings(max_examples=30, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000))
def test_roll_commutes_with_the_pi_turn(n, index):
    _, mech = random_mech(n, index)
    rng = np.random.default_rng(index)
    theta0, x = rng.uniform(0, 2 * math.pi, 200), rng.uniform(-2, 2, 200) * mech.X_rev
    m = mech.num_states
    assert (mech.roll_state(theta0 + math.pi, x) == (mech.roll_state(theta0, x) + m // 2) % m).all()


@settings(max_examples=30, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000), xr=st.floats(-2.0, 2.0))
def test_roll_state_is_a_monotone_degree_one_circle_map(n, index, xr):
    _, mech = random_mech(n, index)
    x = xr * mech.X_rev
    theta = np.linspace(0, 2 * math.pi, 20001)[:-1]
    s = mech.roll_state(theta, x)
    # Going once round the circle in theta, the image goes once round the states, never back:
    # the forward steps (mod m) add up to exactly m.
    steps = np.mod(np.diff(np.append(s, s[0])), mech.num_states)
    assert int(steps.sum()) == mech.num_states


@settings(max_examples=30, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000))
def test_roll_by_zero_is_a_squeeze(n, index):
    _, mech = random_mech(n, index)
    theta = np.random.default_rng(index).uniform(0, 2 * math.pi, 100)
    assert (mech.roll_state(theta, 0.0) == mech.squeeze(theta)).all()


# ------------------------------------------------------------------ squeeze
@pytest.mark.parametrize("index", range(6))
def test_squeeze_agrees_with_brute_force_descent_of_d(index):
    hull, mech = random_mech(3 + 2 * index, index, seed=9)
    g = GridDescent(hull)
    theta = np.random.default_rng(index).uniform(0, 2 * math.pi, 400)
    theta = theta[~g.near_maximum(theta)]
    got = mech.state_theta[mech.squeeze(theta)]
    assert (circular_gap(got, g.squeeze_angle(theta)) < 2 * g.h).all()


def test_squeeze_of_trapezoid_edge_orientations(trap):
    # The unstable [2, 1] (1.107149) and [2, 0] (3.283490) turn to the states at 1.768192 and pi.
    assert trap.squeeze(trap.edge_theta).tolist() == trap.edge_orientation_base.tolist()
    hull = np.array(TRAPEZOID, float)
    g = GridDescent(hull)
    np.testing.assert_allclose(circular_gap(trap.state_theta[trap.squeeze(trap.edge_theta)], g.squeeze_angle(trap.edge_theta)),
                               0, atol=2 * g.h)


@settings(max_examples=30, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000))
def test_squeeze_fixes_every_state(n, index):
    _, mech = random_mech(n, index)
    assert mech.squeeze(mech.state_theta).tolist() == list(range(mech.num_states))


# ------------------------------------------------------------------ thresholds
@pytest.mark.parametrize("index", range(5))
def test_thresholds_are_the_translations_to_the_maxima_of_d(index):
    hull, mech = random_mech(4 + index, index, seed=12)
    g = GridDescent(hull)
    maxima = np.array([refine_maximum(hull, t, g.h) for t in g.maxima])
    assert len(maxima) == mech.num_states
    for theta in [float(mech.state_theta[0]), float(mech.edge_theta[-1]), 1.2345]:
        lifted = np.concatenate([maxima + 2 * math.pi * k for k in (-1, 0, 1)])
        ahead = np.sort(lifted[lifted > theta])[:3]
        behind = np.sort(lifted[lifted < theta])[::-1][:3]
        want_pos = [quad_d(hull, theta, t) for t in ahead]
        want_neg = [quad_d(hull, theta, t) for t in behind]
        got = mech.thresholds(theta, -mech.X_rev, mech.X_rev)
        np.testing.assert_allclose(got[got > 0][:3], want_pos, atol=TOL_QUAD * mech.X_rev * 10)
        np.testing.assert_allclose(got[got < 0][::-1][:3], want_neg, atol=TOL_QUAD * mech.X_rev * 10)


@settings(max_examples=30, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000))
def test_outcome_steps_by_one_state_at_each_threshold(n, index):
    _, mech = random_mech(n, index)
    theta = float(np.random.default_rng(index).uniform(0, 2 * math.pi))
    T = mech.thresholds(theta, -mech.X_rev, mech.X_rev)
    eps = 1e-7 * mech.X_rev
    before, after = mech.roll_state(theta, T - eps), mech.roll_state(theta, T + eps)
    assert (np.mod(after - before, mech.num_states) == 1).all()
    # and is constant between consecutive thresholds
    mids = 0.5 * (T[:-1] + T[1:])
    assert (mech.roll_state(theta, mids) == after[:-1]).all()


def test_wrap_angle_is_the_signed_difference_in_minus_pi_to_pi():
    from squeezeroll.models.mechanics import wrap_angle
    a = np.linspace(-20.0, 20.0, 4001)
    w = wrap_angle(a)
    assert np.all(w >= -math.pi) and np.all(w < math.pi)
    assert np.allclose(np.cos(w), np.cos(a)) and np.allclose(np.sin(w), np.sin(a))
    assert wrap_angle(math.pi) == -math.pi and wrap_angle(0.25) == 0.25
