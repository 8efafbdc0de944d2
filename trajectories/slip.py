"""Slip at each jaw contact, measured geometrically from the simulated motion.

A hull vertex is in contact with a jaw while its gap to the jaw's face is at most
``touch_tol``.  While a vertex stays in contact its tangential coordinate in the jaw's frame
(x along the lower jaw; x minus the upper jaw's position along the upper jaw) must not change
if it rolls without slipping: rolling pivots the part on the vertex, and handing the contact on
to the next vertex (an edge landing flat) is no slip either.  The slip of a step is the largest
tangential move of a vertex in contact at both of its ends; slips add up over a phase.  A
sticking contact still creeps in SAP (its friction is regularised), slowly and steadily, so the
slip that is judged is the *burst*: the largest slip within a short window of steps.  Sliding
for want of friction comes in bursts far above the creep in any window.

A jaw that touches no vertex has lost its grip: during a roll that is a failure too (the part
may come back anywhere), so the samples without contact are counted per segment.

This is independent of Drake's ContactResults slip speeds, whose integral under-counts sliding
that chatters between sticking and slipping.  The threshold (SimulationConfig.slip_threshold)
is justified against the measured creep floor in reports/simulation_agreement.md.
"""
from typing import NamedTuple

import numpy as np


class ContactSlip(NamedTuple):
    """contact_slip's result, per segment: total, burst (n_segments, 2) part units and lost
    (n_segments, 2) samples, column 0 the lower jaw; free (n_segments,) samples in which neither
    jaw touches the part (it flies)."""
    total: np.ndarray
    burst: np.ndarray
    lost: np.ndarray
    free: np.ndarray


def vertex_positions(hull, p_x, p_y, theta):
    """(T, n, 2) hull vertices in the jaw frame for part poses (T,) (part units, rad)."""
    c, s = np.cos(theta), np.sin(theta)
    x = c[:, None] * hull[None, :, 0] - s[:, None] * hull[None, :, 1] + p_x[:, None]
    y = s[:, None] * hull[None, :, 0] + c[:, None] * hull[None, :, 1] + p_y[:, None]
    return x, y


def contact_slip(hull, p_x, p_y, theta, lower_y, upper_x, segment, n_segments, touch_tol, window=1,
                 upper_tilt_rad=0.0):
    """ContactSlip: slip per segment and jaw, and contact losses (total, burst, lost), each
    (n_segments, 2), column 0 the lower jaw, and free flight.  total: the slip over the segment; burst: the largest slip within
    ``window`` consecutive steps of it (part units; a segment shorter than the window gets its
    total); lost: the number of samples in which no vertex touches the jaw.  window: steps, one
    number or (n_segments,) one per segment.

    hull: (n, 2) part units, part frame.  p_x, p_y, theta, lower_y, upper_x: (T,) logged part
    pose and jaw positions (part units, rad; the upper jaw's face passes through (upper_x, 0),
    turned by ``upper_tilt_rad``: y = 0 untilted).  segment: (T,) the segment (phase) of each
    sample; a step belongs to the segment of its end.  touch_tol: part units.  Gaps and
    tangential coordinates at the upper jaw are measured along and across its (tilted) face.
    """
    x, y = vertex_positions(hull, p_x, p_y, theta)
    c, s = np.cos(upper_tilt_rad), np.sin(upper_tilt_rad)
    x_U, y_U = x - upper_x[:, None], y  # from the upper face's origin, in the jaw frame
    upper_gap, upper_along = s * x_U - c * y_U, c * x_U + s * y_U  # below the face; along it
    total = np.zeros((n_segments, 2))
    burst = np.zeros((n_segments, 2))
    lost = np.zeros((n_segments, 2), dtype=int)
    free = np.ones(len(segment), dtype=bool)
    seg = segment[1:]
    windows = np.broadcast_to(np.maximum(1, np.asarray(window, dtype=int)), (n_segments,))
    for jaw, (gap, tangential) in enumerate(((y - lower_y[:, None], x), (upper_gap, upper_along))):
        touch = gap <= touch_tol
        both = touch[1:] & touch[:-1]
        move = np.where(both, np.abs(np.diff(tangential, axis=0)), 0.0).max(axis=1)
        np.add.at(total[:, jaw], seg, move)
        np.add.at(lost[:, jaw], segment, ~touch.any(axis=1))
        free &= ~touch.any(axis=1)
        for k in np.unique(seg):  # windows inside one segment only
            m = move[seg == k]
            w = int(windows[k])
            if len(m) <= w:
                burst[k, jaw] = m.sum()
            else:
                c = np.concatenate([[0.0], np.cumsum(m)])
                burst[k, jaw] = (c[w:] - c[:-w]).max()
    return ContactSlip(total, burst, lost, np.bincount(segment[free], minlength=n_segments))


def friction_used(lower_force_N, upper_force_N, part_force_N, min_normal_N, upper_tilt_rad=0.0):
    """(T, 2) |tangential| / normal contact force at the lower and upper jaw per sample (NaN
    where the jaw presses with less than ``min_normal_N``): the friction each jaw's contact uses.

    From the logged generalized contact forces: the lower jaw's joint (along y) takes the normal
    force at the lower contact, the upper jaw's (along x) the x-force at the upper one, and the
    part's the sum of both contact forces on it, so the two missing components follow.  The
    upper face is turned by ``upper_tilt_rad`` (its inward normal (sin, -cos) in the jaw frame).
    Where a jaw touches at two vertices (an edge lies flat) the ratio is of their sum.
    """
    f_part = np.asarray(part_force_N, dtype=float)
    a_y = -np.asarray(lower_force_N, dtype=float)  # on the part, from the lower jaw
    c_x = -np.asarray(upper_force_N, dtype=float)  # on the part, from the upper jaw
    a_x, c_y = f_part[:, 0] - c_x, f_part[:, 1] - a_y
    s, c = np.sin(upper_tilt_rad), np.cos(upper_tilt_rad)
    normal = np.stack([a_y, s * c_x - c * c_y], axis=1)
    tangential = np.abs(np.stack([a_x, c * c_x + s * c_y], axis=1))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(normal >= min_normal_N, tangential / normal, np.nan)
