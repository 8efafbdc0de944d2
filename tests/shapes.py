"""Shapes the tests share: regular polygons and plane rotations."""
import math

import numpy as np


def regular(k, r=1.0):
    """(k, 2) vertices of the regular k-gon of circumradius r, vertex 0 on +x."""
    a = 2 * math.pi * np.arange(k) / k
    return np.column_stack([r * np.cos(a), r * np.sin(a)])


def rot(theta):
    """The 2 x 2 counter-clockwise rotation by theta (rad)."""
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])
