"""Writing a part as a GDSII cell (gdstk), so that a designer can overlay a plan's key
orientations on the layout: the hull on layer 1/0 and, optionally, the part turned to an
orientation between the two jaws.  Reading layouts is models/formats/gds.py.
"""
import datetime
import math
import re
import tempfile
from pathlib import Path

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.units import metres_per

#: write_gds: the jaws on these (layer, datatype); the part's hull on 1/0.
HULL_LAYER, LOWER_JAW_LAYER, UPPER_JAW_LAYER, ROTATED_LAYER = (1, 0), (2, 0), (3, 0), (4, 0)
#: write_gds: finest and coarsest grid, as 10**-k part units.
GRID_DIGITS = (9, 3)
#: write_gds: largest |coordinate| in grid steps (GDSII coordinates are signed 32-bit).
GDS_MAX_STEPS = 1_000_000_000
#: write_gds: jaws extend this x the part's size beyond it on each side, and are this thick.
JAW_OVERHANG_REL, JAW_THICKNESS_REL = 0.25, 0.2
#: write_gds: most vertices per GDSII polygon (the format's 8191 points, one of them closing).
GDS_MAX_POINTS = 8190
#: write_gds: the timestamp stored in the file, fixed so that one part gives the same bytes.
GDS_TIMESTAMP = datetime.datetime(2000, 1, 1)


def write_gds(part, path, *, jaws=None):
    """Write ``part`` as a GDSII file: one cell named after it (characters outside A-Z a-z 0-9 _ ?
    $ become _) holding its hull on layer 1/0, in the part's own units.

    The library's unit is one part unit (metres_per(part.units)); its grid is 10**-k part
    units with the largest k in 3..9 that keeps every coordinate within 1e9 grid steps
    (GDSII coordinates are 32-bit integers), so at least 1e-3 part units.  Coordinates are
    rounded to that grid.  jaws: None, or (theta_rad, mech) with mech a
    models.mechanics.Mechanics of the part's hull: also the part rotated by theta about the
    origin (layer 4/0) and the two jaws touching it, rectangles on 2/0 (lower, its top face
    at the lowest contact) and 3/0 (upper, its bottom face d(theta) above), each reaching
    JAW_OVERHANG_REL x the part's size past it on both sides and JAW_THICKNESS_REL x its size
    thick.  Written atomically; returns the Path.
    """
    import gdstk

    from squeezeroll.models.files import write_atomic
    from squeezeroll.models.hull import bbox_diagonal

    path = Path(path)
    if path.suffix.lower() != ".gds":
        raise SqueezeRollError(f"{path}: write_gds writes GDSII; name the file .gds (given {path.suffix or 'none'!r}).")
    hull = np.asarray(part.hull, dtype=float)
    shapes = [(HULL_LAYER, hull)]
    theta = None
    if jaws is not None:
        theta, mech = jaws
        theta = float(theta)
        if not math.isfinite(theta):
            raise SqueezeRollError(f"{path}: the jaws' orientation must be a finite angle (rad); given {theta!r}.")
        same = np.shape(mech.hull) == hull.shape and np.allclose(mech.hull, hull, rtol=0,
                                                                 atol=1e-12 * bbox_diagonal(hull))
        if not same:
            raise SqueezeRollError(f"{path}: the jaws' Mechanics is of another hull than part {part.name!r}'s.")
        c, s = math.cos(theta), math.sin(theta)
        P_W = hull @ np.array([[c, s], [-s, c]])  # rows R(theta) @ v: the part in the jaw frame
        L, _ = mech.contact_points(theta)
        y0 = float(P_W[L, 1])                     # the lower jaw's face: lowest point of the part
        y1 = y0 + float(mech.jaw_distance(theta))  # the upper jaw's face
        size = bbox_diagonal(hull)
        x0 = P_W[:, 0].min() - JAW_OVERHANG_REL * size
        x1 = P_W[:, 0].max() + JAW_OVERHANG_REL * size
        t = JAW_THICKNESS_REL * size
        shapes += [(ROTATED_LAYER, P_W),
                   (LOWER_JAW_LAYER, np.array([[x0, y0 - t], [x1, y0 - t], [x1, y0], [x0, y0]])),
                   (UPPER_JAW_LAYER, np.array([[x0, y1], [x1, y1], [x1, y1 + t], [x0, y1 + t]]))]
    reach = max(float(np.abs(q).max()) for _, q in shapes)
    digits = next((k for k in range(GRID_DIGITS[0], GRID_DIGITS[1] - 1, -1) if reach * 10.0 ** k <= GDS_MAX_STEPS),
                  None)
    if digits is None:
        raise SqueezeRollError(f"{path}: the part reaches {reach:.3g} {part.units} from the origin, beyond GDSII's "
                               f"32-bit coordinates at a 1e-3 {part.units} grid; move its origin near it.")
    unit_m = metres_per(part.units)
    lib = gdstk.Library(name="squeezeroll", unit=unit_m, precision=unit_m * 10.0 ** -digits)
    cell = lib.new_cell(re.sub(r"[^A-Za-z0-9_?$]", "_", part.name) or "PART")
    for (layer, datatype), q in shapes:
        cell.add(gdstk.Polygon(q, layer=layer, datatype=datatype))
    if theta is not None:
        cell.add(gdstk.Label(f"theta = {theta:.9g} rad", (0.0, 0.0), layer=ROTATED_LAYER[0],
                             texttype=ROTATED_LAYER[1]))
    with tempfile.TemporaryDirectory() as tmp:
        scratch = Path(tmp) / "part.gds"
        lib.write_gds(scratch, max_points=GDS_MAX_POINTS, timestamp=GDS_TIMESTAMP)
        data = scratch.read_bytes()
    write_atomic(path, data)
    return path
