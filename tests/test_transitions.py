"""models/transitions.py: the transition graph as data (paper Fig. 5)."""
import numpy as np
import pytest

from squeezeroll.models.hull import convex_hull
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.random_part import random_polygon
from squeezeroll.models.transitions import transition_graph

import shapes

TRAPEZOID = np.array(shapes.TRAPEZOID, float)


def test_trapezoid_graph_counts():
    # docs/conventions.md: eight edge orientations, four of them states; the four unstable ones
    # each squeeze to a state.
    g = transition_graph(Mechanics(TRAPEZOID))
    assert len(g.nodes) == 8 and sum(n["state"] is not None for n in g.nodes) == 4
    assert sum(e.op == "squeeze" for e in g.edges) == 4


@pytest.mark.parametrize("index", range(8))
def test_edges_agree_with_the_kinematics(index):
    mech = Mechanics(convex_hull(random_polygon(7, 31, index)).vertices)
    g = transition_graph(mech)
    for e in g.edges:
        src, dst = g.nodes[e.src], g.nodes[e.dst]
        assert dst["state"] is not None
        if e.op == "squeeze":
            assert src["state"] is None and int(mech.squeeze(src["theta"])) == dst["state"]
        else:
            # Any translation inside the roll's cell takes the source state to the destination.
            for x in np.linspace(e.lo, e.hi, 7)[1:-1]:
                assert int(mech.roll_state(src["theta"], x)) == dst["state"]
    # every distinct roll function moves at least one state, so it has at least one edge
    assert {e.roll for e in g.edges if e.op == "roll"} == set(range(len(g.rolls)))
