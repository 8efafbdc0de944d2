"""Replay a plan with the kinematics, independently of the planner's recorded sets.

Every start orientation is carried through the operations one by one: a squeeze sends it
to the state of its basin, a roll by x to ``F^-1(F(theta) + x)`` and then the squeeze that
ends the roll.  The sets reached, and the jaw-error margin measured on the orientations
really present before each roll, come from this replay alone.
"""
from dataclasses import dataclass, field

import numpy as np

from squeezeroll.models.mechanics import wrap_angle
from squeezeroll.models.rollsets import distance_to_maxima, margin_to_thresholds
from squeezeroll.models.wells import squeeze_spread

#: Orientations sampled for the ``any`` start (besides every edge orientation and the
#: midpoints between consecutive ones).
DENSE_SAMPLES = 4096
#: Operations x states whose maps the replay forms at once (bounds its memory).
REPLAY_BLOCK = 1 << 20


@dataclass
class Replay:
    """start_theta: (P,) start orientations (rad).  sets: sorted state ids after each operation.
    margins: per roll, the distance (part units) from x to the nearest threshold of the
    orientations before it (None for a squeeze).  first_state: (P,) state id of each start after
    the first operation; step_maps: for each later operation, {state id: state id after it} of the
    states present before it (the nominal outcomes)."""
    start_theta: np.ndarray
    sets: list
    margins: list
    first_state: np.ndarray = None
    step_maps: list = field(default_factory=list)
    initial_states: list = None  # when every start is a state: their ids; else None

    @property
    def final_states(self):
        return self.sets[-1] if self.sets else list(self.initial_states or [])

    @property
    def jaw_error_margin(self):
        m = [x for x in self.margins if x is not None]
        return min(m) if m else None

    @property
    def state_after(self):
        """(P, ops) state id of each start after each operation (P x ops memory: for short plans)."""
        return np.stack(list(self._walk()), axis=1) if self.sets else np.empty((len(self.start_theta), 0), dtype=int)

    @property
    def final_state(self):
        """(P,) state id of each start after the last operation (None without operations)."""
        s = None
        for s in self._walk():
            pass
        return s

    def _walk(self):
        """The (P,) state ids of the starts after each operation, in turn."""
        if not self.sets:
            return
        s = self.first_state
        yield s
        for step in self.step_maps:
            lut = np.full(max(step) + 1, -1, dtype=int)
            lut[list(step)] = list(step.values())
            s = lut[s]
            yield s


def start_orientations(mech, start, samples=DENSE_SAMPLES, seed=0):
    """Start orientations (rad) of a start convention: every edge orientation (``edges``), or
    those, the midpoints between them and ``samples`` seeded random orientations (``any``)."""
    if start == "edges":
        return mech.edge_theta.copy()
    mids = mech.edge_theta + 0.5 * mech.dtheta
    rand = np.random.default_rng(seed).uniform(0.0, 2 * np.pi, samples)
    return np.concatenate([mech.edge_theta, mids, rand])


def replay(mech, operations, theta0, min_well_depth=0.0):
    """Carry the orientations ``theta0`` (rad) through ``operations`` (Squeeze / Roll).

    min_well_depth (part units): wells shallower than this are unreliable (models/wells.py): each
    set then also holds the neighbours a squeeze may end in instead, and the next operation
    starts from them too; the nominal outcomes follow each start.

    After the first operation every start rests in a state, so each later operation is the
    map of the states present (at most num_states): the maps and threshold distances of all
    states are formed for a block of operations at once, and the work is
    O(operations x num_states + starts).
    """
    spread = squeeze_spread(mech, min_well_depth, mech.num_states) if min_well_depth > 0 else None

    def widen(states):  # the states a squeeze may end in, unreliable wells included
        if spread is None:
            return sorted(states)
        return sorted({int(t) % mech.num_states for u in states for t in range(u - spread[0][u], u + spread[1][u] + 1)})

    theta0 = np.asarray(theta0, dtype=float)
    sets, margins, maps = [], [], []
    first = None
    if len(operations):
        op = operations[0]
        if op.kind == "squeeze":
            first = mech.squeeze(theta0)
            margins.append(None)
        else:
            margins.append(float(margin_to_thresholds(mech, mech.F(theta0), [op.x])[0]))
            first = mech.roll_state(theta0, op.x)
        sets.append(widen(set(first.tolist())))
    S = mech.num_states
    rest = operations[1:]
    block = max(1, REPLAY_BLOCK // max(S, 1))
    for b in range(0, len(rest), block):
        ops = rest[b:b + block]
        x = np.array([op.x if op.kind == "roll" else 0.0 for op in ops])
        Y = mech.state_F[None, :] + x[:, None]             # (ops, S): F of each state after the roll
        image = np.mod(mech.basin(Y), S).tolist()
        near = distance_to_maxima(mech, Y).tolist()
        for op, row, dist in zip(ops, image, near):
            cur = sets[-1]
            if op.kind == "squeeze":    # a squeeze leaves a state where it is
                margins.append(None)
                maps.append({s: s for s in cur})
                sets.append(cur)
                continue
            margins.append(min(dist[s] for s in cur))
            step = {s: row[s] for s in cur}
            maps.append(step)
            sets.append(widen(set(step.values())))
    s0 = mech.squeeze(theta0)
    off = np.abs(wrap_angle(mech.state_theta[s0] - theta0))
    initial = sorted(set(s0.tolist())) if len(theta0) and off.max() <= 1e-9 else None
    return Replay(start_theta=theta0, sets=sets, margins=margins, first_state=first, step_maps=maps,
                  initial_states=initial)


@dataclass
class Column:
    """One column of a plan drawing: orientations (rad), their labels and the state id each
    squeeze would take them to (the colour of the arrows into them)."""
    title: str
    thetas: np.ndarray
    labels: list
    ids: list


def orientations_before(mech, operations, theta0):
    """(P, ops) orientation (rad) of each start before each operation (the replay's states), and the Replay."""
    rep = replay(mech, operations, theta0)
    before = np.empty((len(theta0), len(operations)))
    if len(operations):
        before[:, 0] = theta0
        before[:, 1:] = mech.state_theta[rep.state_after[:, :-1]]
    return before, rep


def plan_columns(mech, start_thetas, start_labels, operations, start_title):
    """Columns of possible orientations before and after each operation, and the arrows.

    Returns (columns, arrows) with arrows[k] a list of (i, j): item i of column k goes to
    item j of column k + 1.  The transitions come from the mechanics (replay), not the plan.
    """
    labels = [f"[{e},{j}]" for e, j in mech.state_label]
    theta = np.asarray(start_thetas, dtype=float)
    cols = [Column(start_title, theta, list(start_labels), np.asarray(mech.squeeze(theta)).tolist())]
    arrows = []
    for k, op in enumerate(operations, start=1):
        if op.kind == "squeeze":
            s, title = mech.squeeze(theta), f"{k}: after\ns"
        else:
            s, title = mech.roll_state(theta, op.x), f"{k}: after\n" + rf"$r_{{{op.x:.2f}}}$"
        ids = sorted(set(np.asarray(s).tolist()))
        pos = {sid: k for k, sid in enumerate(ids)}
        arrows.append([(i, pos[int(sid)]) for i, sid in enumerate(np.asarray(s))])
        cols.append(Column(title, mech.state_theta[ids], [labels[k] for k in ids], ids))
        theta = mech.state_theta[ids]
    return cols, arrows
