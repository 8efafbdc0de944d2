"""models/symmetry.py: geometric symmetry of the hull and symmetry of its jaw-distance function.

Truth: a regular k-gon has k-fold symmetry; d has period pi, so the mechanical order is
lcm(k, 2) for these shapes (an equilateral triangle's width function has period pi/3); a
random polygon has none.  Both orders are invariant under rotating, translating and scaling.
"""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.models.symmetry import hull_symmetry_order, mechanical_symmetry_order
from shapes import regular, rot

TOL = 1e-9


SHAPES = {
    # name: (vertices, shape order k, mechanical order g)
    "square": (regular(4), 4, 4),
    "regular hexagon": (regular(6), 6, 6),
    "equilateral triangle": (regular(3), 3, 6),
    "rectangle 3 x 1": (np.array([[0, 0], [3, 0], [3, 1], [0, 1]], float), 2, 2),
    "regular pentagon": (regular(5), 5, 10),
}


def orders(vertices):
    hull = make_part(vertices, units="um").hull
    return hull_symmetry_order(hull), mechanical_symmetry_order(Mechanics(hull))


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_symmetry_orders_of_regular_shapes(name):
    vertices, k, g = SHAPES[name]
    assert orders(vertices) == (k, g)
    assert g == math.lcm(k, 2)


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_symmetry_orders_are_invariant_under_rotation_translation_and_scale(name):
    vertices, k, g = SHAPES[name]
    rng = np.random.default_rng(len(name))
    for _ in range(10):
        moved = rng.uniform(1e-3, 1e3) * vertices @ rot(rng.uniform(0, 2 * math.pi)).T + rng.normal(size=2) * 50
        assert orders(moved) == (k, g)


@settings(max_examples=40, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000))
def test_random_part_is_asymmetric_with_mechanical_order_two(n, index):
    assert orders(random_polygon(n, 0, index)) == (1, 2)


@settings(max_examples=20, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000), angle=st.floats(0, 2 * math.pi))
def test_random_part_orders_are_rotation_invariant(n, index, angle):
    v = random_polygon(n, 0, index)
    assert orders(v @ rot(angle).T) == orders(v)


def test_mechanical_order_divides_the_number_of_states():
    for vertices, k, g in SHAPES.values():
        mech = Mechanics(make_part(vertices, units="um").hull)
        assert mech.num_states % g == 0
        # d really is periodic with 2 pi / g
        theta = np.linspace(0, 2 * math.pi, 997)
        np.testing.assert_allclose(mech.jaw_distance(theta + 2 * math.pi / g), mech.jaw_distance(theta), atol=TOL)


def test_slightly_perturbed_square_has_only_its_own_symmetry():
    # Moving one corner by 1e-3 of the size breaks the 4-fold symmetry well above SYM_TOL.
    v = regular(4)
    v[0] += [1e-3, 0]
    k, g = orders(v)
    assert k == 1
    assert g == 2
