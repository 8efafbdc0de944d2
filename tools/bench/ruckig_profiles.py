"""Benchmark: our jerk-limited profiles (trajectories/profiles.py) against Ruckig's, on the moves a
plan makes.

Every move of a squeezeroll trajectory is one axis, rest to rest (a roll moves the upper jaw, a
squeeze the lower one; the other axis holds or is compliant), so the comparison is per axis:
for random distances and limits, the duration of our closed-form time-optimal S-curve against
Ruckig's time-optimal one (the same problem: zero start and end velocity and acceleration,
|v| <= vmax, |a| <= amax, |j| <= jmax), the peaks of both against the limits (ours from
``Profile.peaks``, Ruckig's sampled at 1/4000 of the duration), and the time to compute one.
Ruckig is not a dependency: ``pip install ruckig`` to run this.

    python tools/bench/ruckig_profiles.py [--moves 2000] [--seed 0]
"""
import argparse
import platform
import time

import numpy as np

from squeezeroll.trajectories.profiles import scurve

SAMPLES = 4001


def ruckig_move(distance, vmax, amax, jmax):
    """(duration s, peak |v|, |a|, final position, seconds to calculate) of Ruckig's rest-to-rest move."""
    from ruckig import InputParameter, Result, Ruckig, Trajectory
    inp = InputParameter(1)
    inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [0.0], [0.0]
    inp.target_position, inp.target_velocity, inp.target_acceleration = [distance], [0.0], [0.0]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [vmax], [amax], [jmax]
    traj = Trajectory(1)
    otg = Ruckig(1)
    t0 = time.perf_counter()
    result = otg.calculate(inp, traj)
    spent = time.perf_counter() - t0
    if result not in (Result.Working, Result.Finished):
        raise RuntimeError(f"ruckig: {result}")
    T = traj.duration
    p = v = a = None
    peaks = np.zeros(3)
    for t in np.linspace(0.0, T, SAMPLES):
        p, v, a = traj.at_time(t)
        peaks = np.maximum(peaks, [abs(v[0]), abs(a[0]), 0.0])
    return T, peaks[0], peaks[1], p[0], spent


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--moves", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    rel, over_ours, over_ruckig, end_err = [], 0, 0, 0.0
    t_ours = t_ruckig = 0.0
    for _ in range(args.moves):
        # Distances from 1e-3 to 10 diagonals; limits around the defaults (0.25 diag/s, 2 diag/s^2, 20 diag/s^3).
        D = float(10 ** rng.uniform(-3, 1)) * rng.choice([-1, 1])
        vmax, amax, jmax = 0.25 * 10 ** rng.uniform(-1, 1), 2.0 * 10 ** rng.uniform(-1, 1), 20 * 10 ** rng.uniform(-1, 1)
        t0 = time.perf_counter()
        ours = scurve(D, vmax, amax, jmax)
        t_ours += time.perf_counter() - t0
        T, pv, pa, p_end, spent = ruckig_move(D, vmax, amax, jmax)
        t_ruckig += spent
        rel.append(ours.duration / T - 1.0)
        v, a, j = ours.peaks()
        over_ours += v > vmax * (1 + 1e-9) or a > amax * (1 + 1e-9) or j > jmax * (1 + 1e-9)
        over_ruckig += pv > vmax * (1 + 1e-9) or pa > amax * (1 + 1e-9)
        end_err = max(end_err, abs(p_end - D) / abs(D))
    rel = np.array(rel)
    print(f"machine: {platform.machine()}, Python {platform.python_version()}; {args.moves} rest-to-rest moves")
    print(f"duration ours / ruckig - 1: min {rel.min():+.2e}, median {np.median(rel):+.2e}, max {rel.max():+.2e}")
    print(f"limits exceeded: ours {over_ours}, ruckig {over_ruckig} of {args.moves}; ruckig's end error "
          f"{end_err:.1e} (relative)")
    print(f"time to compute one profile: ours {1e6 * t_ours / args.moves:.1f} us (Python), ruckig "
          f"{1e6 * t_ruckig / args.moves:.1f} us (C++ calculate)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
