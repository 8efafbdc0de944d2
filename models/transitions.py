"""The transition graph of a part (paper Fig. 5): its edge orientations as nodes, the
operations as labelled edges.

A squeeze takes each unstable edge orientation to the state of its basin; each distinct
roll function within the stroke takes every state it moves to its image.  Data only: the
figure (reports/figures.py) and the reports draw it.
"""
from dataclasses import dataclass

from squeezeroll.models.rollsets import distinct_roll_maps


@dataclass(frozen=True)
class Transition:
    """src, dst: edge-orientation indices.  op: "squeeze" or "roll"; for a roll, ``roll`` is its
    index among the distinct roll functions and x, lo, hi its translation and cell (part units)."""
    src: int
    dst: int
    op: str
    roll: int = None
    x: float = None
    lo: float = None
    hi: float = None


@dataclass(frozen=True)
class TransitionGraph:
    """nodes: one dict per edge orientation (theta rad, edge, jaw, state id or None);
    rolls: the distinct roll functions (x, lo, hi, image over states); edges: Transitions."""
    nodes: list
    rolls: list
    edges: list

    def to_dict(self):
        return {"nodes": self.nodes,
                "rolls": [{"x": x, "lo": lo, "hi": hi, "image": img.tolist()} for x, lo, hi, img in self.rolls],
                "edges": [vars(e) for e in self.edges]}


def transition_graph(mech, stroke=None):
    """The TransitionGraph of ``mech`` with the roll functions of [-stroke, stroke] (default X_rev)."""
    stroke = mech.X_rev if stroke is None else stroke
    state_of = {int(k): s for s, k in enumerate(mech.state_edge)}
    nodes = [{"theta": float(t), "edge": e, "jaw": j, "state": state_of.get(k)}
             for k, (t, (e, j)) in enumerate(zip(mech.edge_theta, mech.edge_orientation_label))]
    edges = [Transition(k, int(mech.state_edge[mech.edge_orientation_base[k]]), "squeeze")
             for k in range(len(nodes)) if k not in state_of]
    rolls = distinct_roll_maps(mech, stroke)
    for r, (x, lo, hi, image) in enumerate(rolls):
        edges += [Transition(int(mech.state_edge[s]), int(mech.state_edge[t]), "roll", r, x, lo, hi)
                  for s, t in enumerate(image.tolist()) if t != s]
    return TransitionGraph(nodes=nodes, rolls=rolls, edges=edges)
