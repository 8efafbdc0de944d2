"""What the trajectory does to a part, by the exact kinematics (no simulation): the planned
part orientation and the positions of both jaws, at any times, from one start orientation.

The part starts touching the upper jaw (face at y = 0) in orientation theta0 with the gripper
open.  A push of the lower jaw (a compliant axis with a force, jaw_trajectory.py) closes the
free gap at its damper's speed and meets the part when the gap reaches d(theta0); with the
upper jaw compliant (a squeeze) the part then rolls without slipping towards the state of its
basin (d decreases monotonically on the way) at the rate of
``jaw_trajectory.squeeze_seconds_per_rad``, the upper jaw following by -(F(theta) - F(theta0)).
With the upper jaw holding (a grasp at an edge orientation) the part keeps its orientation.  A
position move of the lower jaw (the approach) stops where it would meet the part.  A roll by x
follows ``Mechanics.roll_theta``.  Angles are lifted (continuous) radians; lengths part units;
times s.
"""
import math
from dataclasses import dataclass

import numpy as np

from squeezeroll.trajectories.jaw_trajectory import squeeze_seconds_per_rad

#: Samples of the monotone path a squeeze follows (its time law and the inverse of d by interpolation).
PATH_SAMPLES = 2001


@dataclass
class Prediction:
    """times: (T,) s.  theta: (T,) rad (lifted).  lower_y, upper_x: (T,) part units.
    theta_end, lower_y_end, upper_x_end: (phases,) orientation and jaw positions at each phase's
    end.  state_after: (phases,) the state id the part rests in after each phase (-1 while it
    is not grasped in a state)."""
    times: np.ndarray
    theta: np.ndarray
    lower_y: np.ndarray
    upper_x: np.ndarray
    theta_end: np.ndarray
    lower_y_end: np.ndarray
    upper_x_end: np.ndarray
    state_after: np.ndarray

    @property
    def final_state(self):
        return int(self.state_after[-1])


def predict(traj, theta0, times=None):
    """Prediction of JawTrajectory ``traj`` from start orientation ``theta0`` (rad) at ``times``
    (s; default the phase boundaries only)."""
    mech = traj.mech
    times = np.asarray([] if times is None else times, dtype=float)
    out_theta = np.zeros_like(times)
    out_y = np.zeros_like(times)
    out_x = np.zeros_like(times)
    theta, y, x, grasped = float(theta0), traj.y_open, 0.0, False
    theta_end, y_end, x_end, state_after = [], [], [], []
    phase_of = traj.phase_at(times) if len(times) else np.zeros(0, dtype=int)
    for ph in traj.phases:
        sel = np.flatnonzero(phase_of == ph.index)
        tau = np.concatenate([times[sel] - ph.t0, [ph.duration]])
        lo, up = ph.lower, ph.upper
        th = np.full(len(tau), theta)
        ys = np.full(len(tau), y)
        xs = np.full(len(tau), x)
        if up.mode == "position" and up.profile is not None:  # a roll: x > 0 moves the upper jaw left
            shift = up.position(tau)[0]
            th = np.asarray(mech.roll_theta(theta, -shift), dtype=float)
            xs = x + shift
            ys = -np.asarray(mech.jaw_distance(th), dtype=float)
        elif lo.mode == "compliant" and lo.force_N > 0:  # a push: closes the free gap, then squeezes or grips
            d0 = float(mech.jaw_distance(theta))
            speed = lo.force_N / lo.damping_N_s if lo.damping_N_s > 0 else math.inf
            free = max(-y - d0, 0.0)
            contact = free / speed  # s into the phase when the jaw meets the part
            ys = -(d0 + free - np.minimum(speed * tau, free) if math.isfinite(speed) else np.full(len(tau), d0))
            if up.mode == "compliant":
                th, xs, d_at = _squeeze(mech, theta, x, tau - contact, force_N=lo.force_N, speed=speed,
                                        damping_N_s=up.damping_N_s)
                ys = np.where(tau >= contact, -d_at, ys)
            grasped = grasped or bool(tau[-1] >= contact)
        elif lo.mode == "position" and lo.profile is not None:  # the approach: stops where it meets the part
            ys = -np.maximum(-(y + lo.position(tau)[0]), float(mech.jaw_distance(theta)))
        out_theta[sel], out_y[sel], out_x[sel] = th[:-1], ys[:-1], xs[:-1]
        theta, y, x = float(th[-1]), float(ys[-1]), float(xs[-1])
        theta_end.append(theta)
        y_end.append(y)
        x_end.append(x)
        state_after.append(int(mech.squeeze(theta)) if grasped and _at_state(mech, theta) else -1)
    return Prediction(times=times, theta=out_theta, lower_y=out_y, upper_x=out_x, theta_end=np.array(theta_end),
                      lower_y_end=np.array(y_end), upper_x_end=np.array(x_end),
                      state_after=np.array(state_after, dtype=int))


def _at_state(mech, theta, tol=1e-9):
    return abs(float(mech.squeeze_theta(theta)) - theta) <= tol


def _squeeze(mech, theta, x, elapsed, *, force_N, speed, damping_N_s):
    """Orientation, upper-jaw x and jaw distance ``elapsed`` s (array; < 0: not yet in contact)
    into a push's squeeze of a part at ``theta`` (rad) with the upper jaw at ``x``."""
    target = float(mech.squeeze_theta(theta))
    th = np.full(len(elapsed), theta)
    if abs(target - theta) >= 1e-12:
        path = np.linspace(theta, target, PATH_SAMPLES)
        rate = squeeze_seconds_per_rad(mech, path, damping_N_s=damping_N_s, force_N=force_N, speed=speed)
        seconds = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.abs(np.diff(path)))])
        th = np.interp(np.maximum(elapsed, 0.0), seconds, path)
    xs = x - (np.asarray(mech.F(th)) - float(mech.F(theta)))
    return th, xs, np.asarray(mech.jaw_distance(th), dtype=float)
