"""The friction a roll needs at speed: the quasi-static bound plus the impulse of each edge landing.

A roll turns the part at omega = dx/dt / d (``dx = d dtheta``, models/mechanics.py), which is
continuous; but when an edge lands flat on the *upper* jaw (the held one) the pivot on that
jaw jumps from vertex b to vertex c, and with it the vertical velocity of the part's centre of
mass and of the compliant lower jaw, by ``dv = omega (b_x - c_x)`` (jaw frame; always towards
the lower jaw).  The contacts must deliver that momentum change as an impulse: on the lower jaw
(mass m_j) through the lower contact a, ``P_a = (P_ax, -m_j dv)``, and on the part through a and
the landing vertex c, ``P_a + P_c = (0, m dv)`` with no moment about the centre of mass (omega
does not jump), which fixes ``P_ax``.  Spread over the landing time t_c, the impulse adds
``P / t_c`` to the quasi-static forces of the new contact pair (a, c), ``N (c - a) / d`` at a,
and the landing needs ``max |f_x| / f_n`` over a and c.  An edge landing on the lower jaw moves
only the lower jaw: its impulse runs along the new contact line, like the quasi-static forces,
and needs no more friction than they do.

``dynamic_roll_friction`` is the larger of the closed-form quasi-static need
(roll_friction.roll_friction_closed_form) and every upper landing's need at the jaw speed
there.  As the speed (or the mass) goes to zero it is the quasi-static need.  The model holds
the two contact forces of the closed form (no gravity, no adhesion) and a landing time that is
the contact's own: in the Drake simulation, its time step (trajectories/dynamic_need.py).

Units: part units and s inside; masses kg, forces N (LandingInertia).  The part's moment of
inertia does not enter: omega does not jump.
"""
import math
from dataclasses import asdict, dataclass

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import rotation
from squeezeroll.verify.roll_friction import roll_friction_closed_form, roll_pieces


@dataclass(frozen=True)
class LandingInertia:
    """What a landing accelerates.  mass_kg: the part; com_P: its centre of mass in the part
    frame (part units);
    jaw_mass_kg: the compliant lower jaw; preload_N: its grip force; landing_time_s: the time
    over which a landing's impulse is delivered; length_unit_m: metres per part unit."""
    mass_kg: float
    com_P: tuple
    jaw_mass_kg: float
    preload_N: float
    landing_time_s: float
    length_unit_m: float

    def __post_init__(self):
        for name in ("mass_kg", "jaw_mass_kg"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise SqueezeRollError(f"LandingInertia: '{name}' must be a non-negative number; given {v!r}.")
        for name in ("preload_N", "landing_time_s", "length_unit_m"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise SqueezeRollError(f"LandingInertia: '{name}' must be a positive number; given {v!r}.")

    def to_dict(self):
        d = asdict(self)
        d["com_P"] = [float(c) for c in self.com_P]
        return d


@dataclass(frozen=True)
class Landing:
    """One edge landing of a roll: the orientation (rad), the jaw travel from the roll's start
    (part units, signed like x), the jaw that receives the edge (0 lower, 1 upper), the jaw
    speed there (part units / s), and the friction it needs with the impulse."""
    theta: float
    travel: float
    jaw: int
    speed: float
    mu: float


def landings(mech, theta0, x):
    """[(theta rad, travel part units, jaw, (a, b, c))] of the edge landings inside a roll from
    theta0 by x: the lower contact a, the upper vertex b before and c after (jaw 1), or the
    lower vertex a before, c after and the upper b (jaw 0)."""
    pieces = roll_pieces(mech, theta0, x)
    out = []
    forward = x > 0
    for p, nxt in zip(pieces, pieces[1:]):
        theta = p.theta_b if forward else p.theta_a
        k0, k1 = p.k, nxt.k
        L0, U0, L1, U1 = (int(mech.lower_vertex[k0]), int(mech.upper_vertex[k0]), int(mech.lower_vertex[k1]), int(mech.upper_vertex[k1]))
        travel = float(mech.translation(theta0, theta))
        if U0 != U1:
            out.append((theta, travel, 1, (L0, U0, U1)))
        elif L0 != L1:
            out.append((theta, travel, 0, (L0, U0, L1)))
    return out


def landing_need(mech, theta, vertices, speed, inertia):
    """Friction an upper-jaw landing at orientation ``theta`` (rad) needs at jaw speed ``speed``
    (part units / s, >= 0): ``vertices`` = (a, b, c) as in ``landings``."""
    a_i, b_i, c_i = vertices
    R = rotation(theta)
    a, b, cc = (R @ mech.hull[i] for i in (a_i, b_i, c_i))
    com = R @ np.asarray(inertia.com_P, dtype=float)
    d = float(cc[1] - a[1])
    omega = speed / d
    dv = omega * abs(b[0] - cc[0])  # towards the lower jaw: -y
    u = inertia.length_unit_m
    m, mj = inertia.mass_kg, inertia.jaw_mass_kg
    # Impulses (kg part-unit / s) on the part: at a from the lower jaw, at c from the upper.
    P_ay = mj * dv
    P_cy = -(m + mj) * dv
    ra, rc = a - com, cc - com
    P_ax = (ra[0] * P_ay + rc[0] * P_cy) / (ra[1] - rc[1])
    P_cx = -P_ax
    t = inertia.landing_time_s
    N = inertia.preload_N / u  # kg part-unit / s^2
    qs = N * (cc - a) / d      # quasi-static force on the part at a (the pair a, c)
    f_a = qs + np.array([P_ax, P_ay]) / t
    f_c = -qs + np.array([P_cx, P_cy]) / t
    if f_a[1] <= 0 or f_c[1] >= 0:
        return math.inf
    return max(abs(f_a[0]) / f_a[1], abs(f_c[0]) / -f_c[1])


def landing_needs(mech, theta0, x, speed_at, inertia):
    """[Landing] of a roll from theta0 (rad) by x (part units) when the jaw moves at
    ``speed_at(travel)`` (part units / s at |travel| part units from the start); a landing on
    the lower jaw needs 0 beyond the quasi-static need."""
    out = []
    for theta, travel, jaw, verts in landings(mech, theta0, x):
        v = float(speed_at(abs(travel)))
        need = landing_need(mech, theta, verts, v, inertia) if jaw == 1 else 0.0
        out.append(Landing(theta=float(theta), travel=travel, jaw=jaw, speed=v, mu=float(need)))
    return out


def dynamic_roll_friction(mech, theta0, x, speed_at, inertia):
    """(mu, [Landing]): the friction a roll from theta0 (rad) by x (part units) needs at speed
    (landing_needs): the closed-form quasi-static need, or an upper landing's if larger."""
    found = landing_needs(mech, theta0, x, speed_at, inertia)
    mu = max([roll_friction_closed_form(mech, theta0, x)[0]] + [lg.mu for lg in found])
    return float(mu), found
