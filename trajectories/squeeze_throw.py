"""Where a squeeze's guarded jaw catches up its ramp, and how fast it then spins the part.

A squeeze's lower jaw follows a guarded position ramp (jaw_trajectory.py: a rest-to-rest
profile at the squeeze speed) that never pushes harder than the grip force N; the upper jaw is
compliant with damping c.  Rolling without slip the part turns at the ramp's rate
``v / |d'|`` or, where that is faster than the force can drive it, at the force's rate
``N |d'| / (c d^2)`` (jaw_trajectory.squeeze_time).  There the jaw falls behind its ramp (the
*lag*, part units).  Where the ramp's rate is the slower again, the jaw catches up pushing with
N, turning the part at the force's rate, faster than the ramp's; when the lag is closed the
stiff position loop holds the jaw to the ramp's speed at once, and the part, spinning faster
than the ramp lets it roll, leaves both jaws: it is *thrown*.

Measured on ``random_polygon(8, 4321, 17)`` scaled to 40 um (issue 24, start 7 at 1.05 x the
need at speed): the squeeze after the first roll falls 2.2 um behind its ramp by 196 deg and
catches up at 179.9 deg spinning the part at 1.53 rad/s (this model: 179.1 deg, 1.60 rad/s; the
ramp's rate there 0.52); the part flies 0.22 s through state 168.8 deg and lands at 163.4 deg,
past the maximum of d at 164.2 deg (the state's well is 0.095 um deep on that side), so the
squeeze ends in the neighbouring state.  Where a thrown part lands is not modelled here: a rigid
free flight from the catch-up lands at 167 deg (inside the basin); the simulated one is pushed
further by the contacts' release at the catch-up.  A catch-up is common (most squeezes from just
past a maximum of d have one, at any squeeze speed); it breaks a plan only when the flight
carries the part over a shallow rim.

Units: rad, part units, s, N; damping N s / part unit.
"""
from typing import NamedTuple

import numpy as np

#: Orientations sampled along a squeeze path (from its start to its state).
PATH_SAMPLES = 400
#: Samples of the guarded ramp's position and speed.
PROFILE_SAMPLES = 4001


class CatchUp(NamedTuple):
    """A squeeze's catch-up: its start theta0 and the orientation where the lag is closed (rad),
    the part's spin there at the force's rate and at the ramp's (rad / s, unsigned), and the
    largest lag before it (part units)."""
    theta0: float
    theta: float
    omega_force: float
    omega_ramp: float
    lag_max: float


def squeeze_catch_up(mech, theta0, profile, *, force_N, damping_N_s):
    """CatchUp of the squeeze from ``theta0`` (rad) whose lower jaw follows the guarded ramp
    ``profile`` (profiles.Profile, part units, rest to rest), or None when the jaw never closes a
    lag on the way to the state.

    The turn is followed along PATH_SAMPLES orientations: at each, the part turns at the force's
    rate while the jaw is behind the ramp (or the ramp would outrun the force), else with the
    ramp; the time taken gives the ramp's position, and so the lag.  The slope |d'| is floored at
    1e-3 d as in squeeze_time.
    """
    target = float(mech.squeeze_theta(np.array([theta0]))[0])
    if abs(target - theta0) < 1e-12:
        return None
    path = np.linspace(theta0, target, PATH_SAMPLES)
    d = np.asarray(mech.jaw_distance(path), dtype=float)
    slope = np.maximum(np.abs(np.gradient(d) / np.gradient(path)), 1e-3 * d)
    omega_force = force_N * slope / (damping_N_s * d * d)
    closing = d[0] - d  # the jaw's travel with the part
    step = np.abs(np.diff(path))
    tau = np.linspace(0.0, profile.duration, PROFILE_SAMPLES)
    ramp, ramp_v = (np.abs(a) for a in profile.evaluate(tau)[:2])
    t = lag = lag_max = 0.0
    for k in range(PATH_SAMPLES - 1):
        v = float(np.interp(t, tau, ramp_v))
        if lag <= 0.0 and v <= slope[k] * omega_force[k]:
            t = max(t, float(np.interp(closing[k + 1], ramp, tau)))  # with the ramp
            continue
        t += step[k] / omega_force[k]  # behind it: the force turns the part
        new_lag = float(np.interp(t, tau, ramp)) - closing[k + 1]
        if lag > 0.0 and new_lag <= 0.0:
            v = float(np.interp(t, tau, ramp_v))
            return CatchUp(theta0=float(theta0), theta=float(path[k + 1]), omega_force=float(omega_force[k + 1]),
                           omega_ramp=float(v / slope[k + 1]), lag_max=float(lag_max))
        lag = max(new_lag, 0.0)
        lag_max = max(lag_max, lag)
    return None
