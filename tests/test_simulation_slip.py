"""trajectories/slip.py: geometric slip at the jaw contacts, against motions whose slip is known."""
import math

import numpy as np
import pytest

from squeezeroll.trajectories.slip import contact_slip

#: A unit square, part frame.  The upper jaw's face is at y = 0 (the convention); at p_y = -1 the
#: square fills y in [-1, 0] and a lower jaw at y = -1 grips it.
SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
TOL = 1e-3
#: Round-off of sums of a hundred tangential coordinates.
TOL_ROUND = 1e-12


def run(p_x, p_y, theta, lower_y, upper_x, segment=None, window=1):
    n = len(p_x)
    segment = np.zeros(n, dtype=int) if segment is None else segment
    return contact_slip(SQUARE, np.asarray(p_x), np.asarray(p_y), np.asarray(theta), np.asarray(lower_y),
                        np.asarray(upper_x), segment, int(segment.max()) + 1, TOL, window)[:3]


def test_pivoting_on_a_vertex_is_no_slip():
    # The square, 2 below the upper jaw, turns about vertex 0 (fixed at (0, -2) on a lower jaw at y = -2):
    # vertex 0 stays put, vertex 1 lifts off at once.  The upper jaw, 1 above the square, touches nothing.
    theta = np.linspace(0.0, 0.5, 200)
    z = np.zeros(200)
    total, burst, lost = run(z, z - 2.0, theta, z - 2.0, z)
    assert total[0, 0] == pytest.approx(0.0, abs=TOL_ROUND) and burst[0, 0] == 0.0
    assert lost[0, 0] == 0 and lost[0, 1] > 0  # the lower jaw always touches; the upper one never


def test_sliding_along_the_lower_jaw_counts_the_distance():
    # The square slides by 0.3 along the lower jaw while the upper jaw (at y = 1, moving with it) holds it:
    # the lower contact slips 0.3, the upper none.
    x = np.linspace(0.0, 0.3, 101)
    z = np.zeros(101)
    total, burst, lost = run(x, z - 1.0, z, z - 1.0, x)
    assert total[0, 0] == pytest.approx(0.3)
    assert total[0, 1] == pytest.approx(0.0, abs=TOL_ROUND)
    assert not lost.any()


def test_upper_contact_slip_is_relative_to_the_moving_upper_jaw():
    # The upper jaw moves 0.2 to the left over the gripped square, which stays: the upper contact slips 0.2.
    z = np.zeros(51)
    total, _, _ = run(z, z - 1.0, z, z - 1.0, np.linspace(0.0, -0.2, 51))
    assert total[0, 1] == pytest.approx(0.2) and total[0, 0] == pytest.approx(0.0, abs=TOL_ROUND)


def test_burst_finds_a_short_slide_among_slow_creep():
    # 1000 steps creeping 1e-6 each, and one step of a 0.05 slide: total 0.051, the largest 50-step
    # window holds the slide and 49 steps of creep.
    steps = np.full(1000, 1e-6)
    steps[500] = 0.05
    x = np.concatenate([[0.0], np.cumsum(steps)])
    z = np.zeros(1001)
    total, burst, _ = run(x, z - 1.0, z, z - 1.0, x, window=50)
    assert total[0, 0] == pytest.approx(0.05 + 999e-6)
    assert burst[0, 0] == pytest.approx(0.05 + 49e-6)


def test_slip_is_split_by_segment():
    # Two segments: a slide of 0.1 in the first, at rest in the second.
    x = np.concatenate([np.linspace(0.0, 0.1, 11), np.full(10, 0.1)])
    z = np.zeros(21)
    seg = np.array([0] * 11 + [1] * 10)
    total, burst, _ = run(x, z - 1.0, z, z - 1.0, x, segment=seg, window=3)
    assert total[:, 0] == pytest.approx([0.1, 0.0], abs=TOL_ROUND)
    assert burst[0, 0] == pytest.approx(0.03) and burst[1, 0] == pytest.approx(0.0, abs=TOL_ROUND)


def test_a_vertex_lifting_off_stops_counting():
    # The lower jaw drops 0.5 away while the square (held by the upper jaw, moving with it) slides by 1:
    # the lower contact counts until the gap exceeds TOL, then the samples are lost.
    n = 101
    z = np.zeros(n)
    x = np.linspace(0.0, 1.0, n)
    lower = -1.0 - np.linspace(0.0, 0.5, n)
    total, _, lost = run(x, z - 1.0, z, lower, x)
    first_off = int(np.argmax(-1.0 - lower > TOL))
    assert total[0, 0] == pytest.approx(x[first_off - 1], abs=1e-12)
    assert lost[0, 0] == n - first_off
    assert math.isclose(total[0, 1], 0.0, abs_tol=TOL_ROUND)


def test_each_segment_has_its_own_window():
    # The same steady slide of 1e-3 per step in two segments; windows of 10 and 100 steps.
    x = np.cumsum(np.full(400, 1e-3))
    z = np.zeros(400)
    seg = np.array([0] * 200 + [1] * 200)
    _, burst, _ = run(x, z - 1.0, z, z - 1.0, x, segment=seg, window=np.array([10, 100]))
    assert burst[0, 0] == pytest.approx(10e-3) and burst[1, 0] == pytest.approx(100e-3)


def test_free_flight_counts_the_samples_touching_neither_jaw():
    # The square floats 0.5 below the upper jaw and 0.5 above the lower one for the last 30 samples.
    n = 100
    z = np.zeros(n)
    p_y = np.where(np.arange(n) < 70, -1.0, -1.5)
    lower = np.where(np.arange(n) < 70, -1.0, -2.0)
    seg = np.array([0] * 50 + [1] * 50)
    free = contact_slip(SQUARE, z, p_y, z, lower, z, seg, 2, TOL).free
    assert free.tolist() == [0, 30]


def tilted_run(p_x, p_y, theta, lower_y, upper_x, tilt):
    z = np.zeros(len(p_x), dtype=int)
    return contact_slip(SQUARE, np.asarray(p_x), np.asarray(p_y), np.asarray(theta), np.asarray(lower_y),
                        np.asarray(upper_x), z, 1, TOL, 1, upper_tilt_rad=tilt)[:3]


@pytest.mark.parametrize("tilt", [0.05, -0.1])
def test_a_tilted_upper_face_measures_along_itself(tilt):
    # The square turned by the tilt sits with its top edge flat on the tilted face through (0, 0)
    # (vertex 3 at the origin: p = -R(tilt) (0, 1)).  The upper jaw moves along x by 0.2 while the
    # square stays: along the tilted face the contact moves 0.2 cos(tilt) (the face's direction
    # is (cos, sin)), and the face stays on the edge only to first order: the gap grows by
    # 0.2 sin(tilt), beyond the touch tolerance, so only the steps before it count.  Over a
    # hundredth of that travel every vertex of the edge stays within the tolerance: the slip is
    # 0.002 cos(tilt); the untilted measure would see no contact at all on the far vertex.
    c, s = math.cos(tilt), math.sin(tilt)
    n = 21
    p = -np.array([-s, c])
    z = np.zeros(n)
    ux = np.linspace(0.0, -0.002, n)
    total, _, lost = tilted_run(z + p[0], z + p[1], z + tilt, z - 2.0, ux, tilt)
    assert total[0, 1] == pytest.approx(0.002 * c, rel=1e-9)
    assert lost[0, 1] == 0


def test_pivoting_on_a_tilted_face_is_no_slip():
    # The square, its top edge flat on the tilted face, turns clockwise about vertex 3 (the edge's
    # left end, at the origin), so vertex 2 drops off the face at once: vertex 3 stays put, no slip.
    tilt = 0.08
    theta = np.linspace(tilt, tilt - 0.4, 100)
    c, s = np.cos(theta), np.sin(theta)
    p_x, p_y = s * 1.0, -c * 1.0  # vertex 3 = (0, 1) in the part frame maps to the origin
    z = np.zeros(100)
    total, _, lost = tilted_run(p_x, p_y, theta, z - 5.0, z, tilt)
    assert total[0, 1] == pytest.approx(0.0, abs=TOL_ROUND) and lost[0, 1] == 0
