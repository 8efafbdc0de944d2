"""Random convex polygons by the paper's generator (Sec. V, after Lambert 1994).

An n-gon is n edge vectors summing to zero.  Their x-coordinates are a uniformly random
point of the (n-1)-dimensional unit ball, padded with a zero and rotated into the
hyperplane ``sum = 0`` of R^n; the y-coordinates likewise, independently.  Sorting the
vectors by angle and chaining them gives a convex polygon.  O(n log n).

Each part is drawn from its own stream ``SeedSequence([seed, n, index])``, so a sample is
the same whatever the order or the number of workers that draw it.
"""
import numpy as np

from squeezeroll.models.errors import SqueezeRollError


def hyperplane_basis(n):
    """(n, n-1) orthonormal basis of {v in R^n : sum(v) = 0} (Helmert's).  Column j is the
    image of the j-th axis of R^(n-1) under the rotation that takes the padded axis to 1/sqrt(n)."""
    H = np.zeros((n, n - 1))
    for j in range(1, n):
        H[:j, j - 1] = 1.0 / np.sqrt(j * (j + 1))
        H[j, j - 1] = -j / np.sqrt(j * (j + 1))
    return H


def uniform_in_ball(rng, dim, size=None):
    """Uniform random point(s) of the unit ball of R^dim: (dim,) or (size, dim)."""
    shape = (dim,) if size is None else (size, dim)
    g = rng.standard_normal(shape)
    g /= np.linalg.norm(g, axis=-1, keepdims=True)
    r = rng.random(() if size is None else (size, 1)) ** (1.0 / dim)
    return g * r


def edge_vectors(rng, n):
    """(n, 2) edge vectors of a random n-gon, summing to zero, in generation order."""
    H = hyperplane_basis(n)
    return np.column_stack([H @ uniform_in_ball(rng, n - 1), H @ uniform_in_ball(rng, n - 1)])


def random_polygon(n, seed=0, index=0):
    """Vertices ((n, 2), counter-clockwise) of the random n-gon number ``index`` of ``seed``."""
    if n < 3:
        raise SqueezeRollError(f"random_polygon: a polygon needs n >= 3 vertices; given {n}.")
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), int(n), int(index)]))
    e = edge_vectors(rng, n)
    e = e[np.argsort(np.arctan2(e[:, 1], e[:, 0]), kind="stable")]
    v = np.cumsum(e, axis=0)
    return v - v.mean(axis=0)


def scaled_random_polygon(n, seed, index, across):
    """``random_polygon(n, seed, index)`` scaled so that its two farthest vertices are ``across``
    apart (the same units as ``across``)."""
    v = random_polygon(n, seed, index)
    diameter = float(np.max(np.linalg.norm(v[:, None, :] - v[None, :, :], axis=-1)))
    return v * (across / diameter)
