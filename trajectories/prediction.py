"""What the trajectory does to a part, by the exact kinematics (no simulation): the planned
part orientation and the positions of both jaws, at any times, from one start orientation.

The part starts touching the upper jaw (face at y = 0) in orientation theta0 with the gripper
open.  A guarded close of the lower jaw meets it when the gap reaches d(theta0); with the
upper jaw compliant (a squeeze) the part then rolls without slipping towards the state of its
basin (d decreases monotonically on the way), the upper jaw following by -(F(theta) -
F(theta0)); the jaw stops at d(state).  With the upper jaw holding (a grasp at an edge
orientation) the part keeps its orientation.  A roll by x follows ``Mechanics.roll_theta``.
Angles are lifted (continuous) radians; lengths part units; times s.
"""
from dataclasses import dataclass

import numpy as np

#: Samples of the monotone path a squeeze follows (the inverse of d by interpolation).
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
        if lo.mode == "position" and lo.profile is not None:  # a guarded close
            gap = -(y + lo.position(tau)[0])
            if up.mode == "compliant":
                th, xs, gap_stop = _squeeze(mech, theta, x, gap)
            else:
                gap_stop = float(mech.jaw_distance(theta))
            ys = -np.maximum(gap, gap_stop)
            grasped = grasped or bool(gap[-1] <= gap_stop)
        elif up.mode == "position" and up.profile is not None:  # a roll: x > 0 moves the upper jaw left
            shift = up.position(tau)[0]
            th = np.asarray(mech.roll_theta(theta, -shift), dtype=float)
            xs = x + shift
            ys = -np.asarray(mech.jaw_distance(th), dtype=float)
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


def _squeeze(mech, theta, x, gap):
    """Orientation and upper-jaw x while a closing gap ``gap`` (part units, array) squeezes a part
    at ``theta`` (rad) with the upper jaw at ``x``; and the gap at which the grasp is reached."""
    target = float(mech.squeeze_theta(theta))
    path = np.linspace(theta, target, PATH_SAMPLES)
    d = np.asarray(mech.jaw_distance(path), dtype=float)
    d = np.minimum.accumulate(d)  # monotone along the path (equal up to round-off)
    d_stop = float(d[-1])
    g = np.clip(gap, d_stop, d[0])
    th = np.where(g <= d_stop, target, np.interp(-g, -d, path))  # d decreases along the path: interpolate on -d
    xs = x - (np.asarray(mech.F(th)) - float(mech.F(theta)))
    return th, xs, d_stop
