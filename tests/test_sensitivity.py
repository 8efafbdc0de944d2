"""models/sensitivity.py: the closed-form first-order bounds of the critical events that the
adversarial search (verify/tolerance.py) and the planner's ``tolerance`` objective push against:
a segment's largest turn, the bisection for the largest safe D, and how far a roll's threshold
moves under vertex errors, each against an independent measurement."""
import math

import numpy as np
import pytest

from squeezeroll.models.errors import DegenerateMechanics
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.sensitivity import VertexSensitivity, angle_move, largest_safe
from squeezeroll.verify.evidence import orientations_before

from random_cases import STARTS, case, quick_start

#: Relative slack for comparing bounds with floating-point measurements.
REL = 1e-9


def _random_moves(rng, n, D, count):
    """``count`` (n, 2) vertex moves, every vertex by exactly D in a random direction."""
    a = rng.uniform(0.0, 2 * math.pi, (count, n))
    return list(D * np.stack([np.cos(a), np.sin(a)], axis=-1))



# ---------------------------------------------------------------------- 1. angle_move
@pytest.mark.parametrize("a, D", [(1.0, 0.01), (2.0, 0.3), (1.0, 0.25), (5.0, 2.4), (0.7, 0.34)])
def test_angle_move_is_the_largest_turn_of_a_segment_with_ends_moved_by_D(a, D):
    bound = float(angle_move(D, a))
    assert bound == pytest.approx(math.asin(2 * D / a), rel=1e-15)
    rng = np.random.default_rng(1)
    # Segment from (0, 0) to (a, 0), rotated randomly; each end moves by exactly D.
    phi = rng.uniform(0, 2 * math.pi)
    p = np.zeros(2)
    q = a * np.array([math.cos(phi), math.sin(phi)])
    t1, t2 = rng.uniform(0, 2 * math.pi, (2, 200_000))
    w = (q - p)[None, :] + D * np.column_stack([np.cos(t2) - np.cos(t1), np.sin(t2) - np.sin(t1)])
    turn = np.abs(np.mod(np.arctan2(w[:, 1], w[:, 0]) - phi + math.pi, 2 * math.pi) - math.pi)
    assert turn.max() <= bound * (1 + 1e-12)
    assert turn.max() >= 0.97 * bound  # and the bound is approached: it is the supremum


def test_angle_move_is_infinite_when_the_segment_may_collapse_and_broadcasts():
    assert np.isinf(angle_move(0.5, 1.0)) and np.isinf(angle_move(0.8, 1.0)) and np.isinf(angle_move(0.1, 0.0))
    out = angle_move(np.array([0.0, 0.1, 0.5, 0.6]), 1.0)
    assert out[0] == 0.0 and out[1] == pytest.approx(math.asin(0.2)) and np.isinf(out[2:]).all()
    assert np.allclose(angle_move(0.1, np.array([1.0, 2.0])), np.arcsin([0.2, 0.1]))


def test_largest_safe_is_a_point_where_the_bound_holds_next_to_one_where_it_fails():
    gap = np.array([0.3, 0.05, 0.0, 4.0])
    got = largest_safe(lambda D: 2 * D + D ** 2, gap, 1.0)
    exact = np.sqrt(1 + gap) - 1  # 2 D + D^2 = gap
    assert np.all(2 * got[:2] + got[:2] ** 2 < gap[:2])
    assert got[2] == 0.0 and got[3] == 1.0  # no slack at all; the bound holds up to D_max
    assert np.allclose(got[:2], exact[:2], rtol=1e-8)



# ---------------------------------------------------------------------- thresholds move within their bound
def _orientation(hull, label):
    e, j = label
    d = hull[(e + 1) % len(hull)] - hull[e]
    return math.fmod(-math.atan2(d[1], d[0]) + j * math.pi + 4 * math.pi, 2 * math.pi)


def _wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def _width(hull, theta):
    y = math.sin(theta) * hull[:, 0] + math.cos(theta) * hull[:, 1]
    return float(y.max() - y.min())


def _turn(D, a):
    return math.asin(2 * D / a) if 2 * D < a else math.inf


def _threshold_bound(D, span, a_o, d_o, d_M, diam):
    """The docstring's bound on |T' - T| (models/sensitivity.py), written out again."""
    w_o, w_M = _turn(D, a_o), _turn(D, d_M)
    return (2 * D * span + w_o * (min(diam, d_o + diam * w_o) + 2 * D)
            + w_M * (min(diam, d_M + diam * w_M) + 2 * D))


def _nominal_thresholds(mech, X, x):
    """For a start at F = X rolled by x: {side: (T, idx, lift)} of the nearest maximum of d at or below
    X + x and above it (T: the threshold, part units; idx into mech.max_F; lift in periods)."""
    Y = X + x
    q0 = math.floor((Y - mech.max_F[0]) / mech.X_rev)
    cands = [(float(mech.max_F[k] + q * mech.X_rev), k, q) for q in (q0 - 1, q0, q0 + 1) for k in range(mech.num_states)]
    below = max((c for c in cands if c[0] <= Y), key=lambda c: c[0])
    above = min((c for c in cands if c[0] > Y), key=lambda c: c[0])
    return {"below": (below[0] - X, below[1], below[2]), "above": (above[0] - X, above[1], above[2])}


def _threshold_problems(c, rng, samples):
    """Measured threshold moves against the closed-form bound, for D up to the structural guarantee."""
    mech, plan, hull = c.mech, c.plan, c.mech.hull
    sens = VertexSensitivity(mech)
    D_struct = min(ev.safe_D for ev in sens.structure_events(unstable_starts=plan.start == "edges"))
    if D_struct <= 0:
        return 0, []
    diam = max(float(np.hypot(*(p - q))) for p in hull for q in hull)
    labels_E = mech.edge_orientation_label
    checked, problems = 0, []
    for i, op in enumerate(plan.operations):
        before = orientations_before(mech, plan, c.rep, i)
        if op.kind != "roll" or before is None:
            continue
        labels, Xs, thetas = before
        _, lib_below, lib_above, _ = sens.threshold_safe(np.asarray(Xs), op.x)
        for p, (lab, X, theta_o) in enumerate(zip(labels, Xs, thetas)):
            label = tuple(lab) if isinstance(lab, list) else mech.state_label[lab]
            k_o = labels_E.index(label)
            a_o = float(np.hypot(*(hull[(label[0] + 1) % len(hull)] - hull[label[0]])))
            for side, lib in (("below", lib_below), ("above", lib_above)):
                T, idx, lift = _nominal_thresholds(mech, float(X), op.x)[side]
                if int(lib["maximum"][p]) != idx:
                    problems.append(f"part {c.index}: op {i + 1} from {label}: threshold_safe's {side} maximum is "
                                    f"{int(lib['maximum'][p])}, the nearest is {idx}")
                theta_M = float(mech.max_theta[idx]) + 2 * math.pi * lift
                L, U = (int(v) for v in mech.contact_points(float(mech.max_theta[idx])))
                span = abs(theta_M - float(mech.edge_theta[k_o]))
                d_o, d_M = _width(hull, float(theta_o)), _width(hull, theta_M)
                D = min(D_struct, float(lib["safe"][p]))
                if D <= 0:
                    continue
                moves = _random_moves(rng, len(hull), D, samples)
                for delta in moves:
                    h2 = hull + delta
                    e2 = np.roll(h2, -1, axis=0) - h2
                    if np.any(e2[:, 0] * np.roll(e2, -1, axis=0)[:, 1] - e2[:, 1] * np.roll(e2, -1, axis=0)[:, 0] <= 0):
                        continue
                    try:
                        m2 = Mechanics(h2)
                    except DegenerateMechanics as exc:
                        problems.append(f"part {c.index}: D = {D:.6g} <= structural {D_struct:.6g} breaks the "
                                        f"mechanics: {exc}")
                        continue
                    t_o = float(theta_o) + _wrap(_orientation(h2, label) - float(theta_o))
                    w = h2[U] - h2[L]
                    t_M = theta_M + _wrap(math.pi / 2 - math.atan2(w[1], w[0]) - theta_M)
                    off = np.abs(np.mod(m2.max_theta - t_M + math.pi, 2 * math.pi) - math.pi).min()
                    if off > 1e-9:
                        problems.append(f"part {c.index}: D = {D:.6g}: the maximum with contacts {L}-{U} is gone")
                        continue
                    T2 = float(m2.F(t_M) - m2.F(t_o))
                    bound = _threshold_bound(D, span, a_o, d_o, d_M, diam)
                    checked += 1
                    if abs(T2 - T) > bound * (1 + REL) + 1e-12 * mech.X_rev:
                        problems.append(f"part {c.index}: op {i + 1} from {label} ({side}): threshold moved by "
                                        f"{abs(T2 - T):.6g} > bound {bound:.6g} at D = {D:.6g}")
                    if (T2 >= op.x) if side == "below" else (T2 <= op.x):
                        problems.append(f"part {c.index}: op {i + 1} from {label}: the {side} threshold {T:.9g} "
                                        f"moved to {T2:.9g}, past x = {op.x:.9g}, at D = {D:.6g} <= safe")
    return checked, problems


@pytest.mark.parametrize("index", [3, 5, 7, 11])
def test_thresholds_move_no_more_than_their_bound(index):
    c = case(index, quick_start(index))
    checked, problems = _threshold_problems(c, np.random.default_rng(index), samples=4)
    assert checked > 0
    assert not problems, "\n".join(problems[:5])


@pytest.mark.slow
def test_thresholds_move_no_more_than_their_bound_on_many_parts():
    checked, problems = 0, []
    for index in range(60):
        for start in STARTS:
            k, p = _threshold_problems(case(index, start), np.random.default_rng([index, 5]), samples=12)
            checked += k
            problems += p
    assert checked > 1000
    assert not problems, f"{len(problems)} problems, e.g.\n" + "\n".join(problems[:10])
