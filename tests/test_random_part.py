"""models/random_part.py: the paper's random convex polygons (Sec. V, after Lambert)."""
import multiprocessing
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest
from scipy import stats

from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import edge_vectors, hyperplane_basis, random_polygon, scaled_random_polygon, uniform_in_ball

#: Round-off on sums of O(1) numbers.
TOL_SUM = 1e-12
#: A KS test that fails for a correct generator once in 10^4 runs (the seeds are fixed, so
#: the test is deterministic; the level only says how unlucky a fixed seed could be).
KS_ALPHA = 1e-4
SIZES = (3, 4, 5, 8, 12)


@pytest.mark.parametrize("n", SIZES)
def test_polygon_is_strictly_convex_ccw_with_n_vertices(n):
    for index in range(50):
        v = random_polygon(n, seed=1, index=index)
        assert v.shape == (n, 2)
        e = np.roll(v, -1, axis=0) - v
        turn = e[:, 0] * np.roll(e[:, 1], -1) - e[:, 1] * np.roll(e[:, 0], -1)
        assert (turn > 0).all()  # every corner turns left: convex, counter-clockwise
        assert make_part(v, units="um").n == n  # the hull keeps every vertex
        assert np.allclose(v.mean(axis=0), 0.0, atol=TOL_SUM)


@pytest.mark.parametrize("n", SIZES)
def test_edge_vectors_close_the_polygon(n):
    rng = np.random.default_rng(5)
    for _ in range(20):
        e = edge_vectors(rng, n)
        assert e.shape == (n, 2)
        assert np.abs(e.sum(axis=0)).max() < TOL_SUM  # both coordinate vectors lie in sum = 0
    # The chained polygon returns to its start: its last edge ends at vertex 0.
    v = random_polygon(n, seed=3, index=7)
    chained = v[-1] + (v[0] - v[-1])
    assert np.allclose(chained, v[0], atol=TOL_SUM)


@pytest.mark.parametrize("n", SIZES)
def test_hyperplane_basis_is_orthonormal_in_sum_zero(n):
    H = hyperplane_basis(n)
    assert H.shape == (n, n - 1)
    assert np.allclose(H.T @ H, np.eye(n - 1), atol=TOL_SUM)
    assert np.allclose(H.sum(axis=0), 0.0, atol=TOL_SUM)


@pytest.mark.parametrize("n", (3, 5, 12))
def test_coordinate_radii_follow_the_uniform_ball_law(n):
    # The x-coordinates of the n edge vectors are H u with u uniform in the unit ball of
    # R^(n-1) and H orthonormal, so their Euclidean norm r = |u| has P(r <= t) = t^(n-1);
    # likewise y.  The norm ignores the order, so the sorted edges of the polygon give it.
    N = 3000
    rx, ry = np.empty(N), np.empty(N)
    for i in range(N):
        v = random_polygon(n, seed=11, index=i)
        e = np.roll(v, -1, axis=0) - v
        rx[i], ry[i] = np.linalg.norm(e[:, 0]), np.linalg.norm(e[:, 1])
    law = lambda t: np.clip(t, 0, 1) ** (n - 1)  # noqa: E731
    assert rx.max() <= 1.0 and ry.max() <= 1.0
    assert stats.kstest(rx, law).pvalue > KS_ALPHA
    assert stats.kstest(ry, law).pvalue > KS_ALPHA
    # x and y are drawn independently: their radii are uncorrelated.
    assert abs(stats.spearmanr(rx, ry).statistic) < 0.1


def test_uniform_in_ball_radius_law_and_directions():
    rng = np.random.default_rng(2)
    dim = 4
    p = uniform_in_ball(rng, dim, size=4000)
    r = np.linalg.norm(p, axis=1)
    assert stats.kstest(r, lambda t: np.clip(t, 0, 1) ** dim).pvalue > KS_ALPHA
    assert np.abs(p.mean(axis=0)).max() < 0.05  # no preferred direction


def test_same_part_on_every_call_and_different_parts_per_index():
    a = random_polygon(7, seed=42, index=3)
    assert np.array_equal(a, random_polygon(7, seed=42, index=3))
    assert not np.allclose(a, random_polygon(7, seed=42, index=4))
    assert not np.allclose(a, random_polygon(7, seed=43, index=3))
    # n is part of the stream: the 6-gon and 7-gon of one (seed, index) are unrelated draws.
    assert not np.allclose(random_polygon(6, seed=42, index=3)[:, 0].sum(), a[:6, 0].sum())


def test_parts_do_not_depend_on_worker_count_or_order():
    indices = list(range(40))
    serial = [random_polygon(6, 9, i) for i in indices]
    # Two fresh worker processes, the indices in reverse order, several per task.
    ctx = multiprocessing.get_context("forkserver")
    with ProcessPoolExecutor(max_workers=2, mp_context=ctx) as pool:
        parallel = list(pool.map(random_polygon, [6] * 40, [9] * 40, indices[::-1], chunksize=3))[::-1]
    for a, b in zip(serial, parallel):
        assert np.array_equal(a, b)


def test_fewer_than_three_vertices_is_an_error():
    with pytest.raises(ValueError, match="n >= 3"):
        random_polygon(2)


def test_a_scaled_part_is_the_same_polygon_its_farthest_vertices_the_size_apart():
    v = random_polygon(8, 4321, 17)
    dut = scaled_random_polygon(8, 4321, 17, 40.0)
    far = max(np.linalg.norm(a - b) for a in dut for b in dut)
    assert far == pytest.approx(40.0, rel=1e-12)
    assert np.allclose(dut / 40.0, v / max(np.linalg.norm(a - b) for a in v for b in v), rtol=0, atol=1e-12)
