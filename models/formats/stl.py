"""STL part files (ASCII and binary): an extruded part.  The extrusion axis is the direction
every facet normal is parallel or perpendicular to (the one of least extent if several are,
as for a box); the vertices are projected onto the plane normal to it, seen from its
positive side (u, v, axis right-handed), and the extent along it is the part's thickness.
STL has no units: ``--units`` only.
"""
import struct
from pathlib import Path

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.formats.common import make_outline_part, resolve_units
from squeezeroll.models.formats.selection import WHOLE_FILE, refuse_selector
from squeezeroll.models.units import GIVE_UNITS

#: Facet normals within this angle (rad) of parallel / perpendicular to the axis count as such
#: (more for facets whose rounded coordinates make their normal uncertain, up to MAX_NORMAL_TOL_RAD;
#: thinner slivers are not judged).
NORMAL_TOL_RAD = 1e-4
MAX_NORMAL_TOL_RAD = 0.02
#: Relative rounding of STL coordinates (float32 in binary files, ~6 digits in many ASCII ones).
COORD_REL_NOISE = 1e-6

def _read_stl_triangles(where, data):
    """(T, 3, 3) float array of triangle corners from ASCII or binary STL bytes."""
    if len(data) >= 84:
        (count,) = struct.unpack_from("<I", data, 80)
        if len(data) == 84 + 50 * count:
            if count == 0:
                raise SqueezeRollError(f"{where}: the binary STL has no facets.")
            rec = np.frombuffer(data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]),
                                count=count, offset=84)
            return rec["v"].astype(float)
    head = data[:512].lstrip().lower()
    if not head.startswith(b"solid"):
        if len(data) >= 84:
            (count,) = struct.unpack_from("<I", data, 80)
            raise SqueezeRollError(f"{where}: neither ASCII STL nor a complete binary STL (the header says {count} "
                                   f"facets = {84 + 50 * count} bytes; the file has {len(data)}).")
        raise SqueezeRollError(f"{where}: not an STL file ({len(data)} bytes, no 'solid' header).")
    try:
        text = data.decode("ascii")
    except UnicodeDecodeError:
        raise SqueezeRollError(f"{where}: starts with 'solid' but is not ASCII STL, nor a complete binary STL.") \
            from None
    verts = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        words = line.split()
        if words and words[0].lower() == "vertex":
            try:
                xyz = [float(w) for w in words[1:]]
            except ValueError:
                xyz = []
            if len(xyz) != 3:
                raise SqueezeRollError(f"{where}: line {lineno} must be 'vertex x y z'; given {line.strip()!r}.")
            verts.append(xyz)
    if not verts:
        raise SqueezeRollError(f"{where}: the ASCII STL has no facets.")
    if len(verts) % 3:
        raise SqueezeRollError(f"{where}: the ASCII STL has {len(verts)} vertex lines, not three per facet.")
    return np.array(verts).reshape(-1, 3, 3)


def extrusion_axis(where, tri):
    """Unit extrusion axis of triangles tri ((T, 3, 3)): every facet normal is parallel or
    perpendicular to it; among such axes the one of least extent.

    The axis is a cap's normal, so it is the first facet normal n0, or, when n0 is a side's,
    the first normal n1 not parallel to n0 (a cap) or their cross product (both sides): three
    candidates, each checked against every facet.  A facet's tolerance grows with the noise
    its coordinates' rounding puts on its normal; slivers too thin to have a reliable normal
    are not judged."""
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    n = np.cross(e1, e2)
    area2 = np.linalg.norm(n, axis=1)
    longest = np.max(np.linalg.norm(np.stack([e1, e2, tri[:, 2] - tri[:, 1]], axis=1), axis=2), axis=1)
    altitude = np.divide(area2, longest, out=np.zeros_like(area2), where=longest > 0)
    scale = float(np.abs(tri).max()) or 1.0
    noise = np.divide(COORD_REL_NOISE * scale, altitude, out=np.full_like(area2, np.inf), where=altitude > 0)
    tol = np.maximum(NORMAL_TOL_RAD, noise)
    ok = tol <= MAX_NORMAL_TOL_RAD
    if not ok.any():
        raise SqueezeRollError(f"{where}: every facet of the STL is degenerate (zero area or too thin).")
    n, tol = n[ok] / area2[ok, None], tol[ok]
    pts = tri.reshape(-1, 3)
    cands = [n[0]]
    off = np.abs(n @ n[0]) < np.cos(tol + tol[0])
    if off.any():
        n1 = n[int(np.argmax(off))]
        c = np.cross(n[0], n1)
        cands += [n1, c / np.linalg.norm(c)]
    axes = []
    for a in cands:
        d = np.abs(n @ a)
        if np.all((d >= np.cos(tol)) | (d <= np.sin(tol))):
            a = a * (1.0 if a[np.argmax(np.abs(a))] > 0 else -1.0)  # point along its largest positive component
            axes.append((float(np.ptp(pts @ a)), a))
    if not axes:
        raise SqueezeRollError(f"{where}: not an extruded part: no direction is parallel or perpendicular to every "
                               "facet normal.")
    return min(axes, key=lambda t: t[0])[1]


def load_stl(path, units, select=WHOLE_FILE):
    """Part from an STL mesh of an extruded part (see the module docstring)."""
    where = str(path)
    refuse_selector(where, select, "STL")
    data = Path(path).read_bytes()
    tri = _read_stl_triangles(where, data)
    if not np.isfinite(tri).all():
        raise SqueezeRollError(f"{where}: the STL has non-finite vertex coordinates.")
    if units is None:
        raise SqueezeRollError(f"{where}: STL files carry no units; {GIVE_UNITS}.")
    part_units = resolve_units(where, None, units, "STL carries none")
    axis = extrusion_axis(where, tri)
    e = np.eye(3)[int(np.argmin(np.abs(axis)))]
    u = e - (e @ axis) * axis
    u /= np.linalg.norm(u)
    v = np.cross(axis, u)
    pts = tri.reshape(-1, 3)
    if np.allclose(np.abs(axis), [0, 0, 1]):
        u, v = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])  # extruded along z: keep x and y as they are
    elif np.allclose(np.abs(axis), [1, 0, 0]):
        u, v = np.array([0, 1.0, 0]), np.array([0, 0, 1.0])
    elif np.allclose(np.abs(axis), [0, 1, 0]):
        u, v = np.array([0, 0, 1.0]), np.array([1.0, 0, 0])
    p2 = np.column_stack([pts @ u, pts @ v])
    thickness = float(np.ptp(pts @ axis))
    if thickness <= 0:
        raise SqueezeRollError(f"{where}: the STL is flat (no extent along its extrusion axis); an extruded part "
                               "has two faces.")
    rings = _top_rings(where, tri, pts @ axis, p2)
    part = make_outline_part(where, np.concatenate(rings), part_units, name=Path(path).stem, thickness=thickness,
                             rings=[len(r) for r in rings])
    part.notes[:0] = [f"STL: {len(tri)} facets; extrusion axis ({axis[0]:.6g}, {axis[1]:.6g}, {axis[2]:.6g}), "
                      f"thickness {thickness:.6g} {part_units}; outline projected onto the plane normal to it, "
                      f"seen from its positive side: the boundary of its top face ({len(rings)} ring"
                      f"{'s' if len(rings) > 1 else ''})"]
    return part


def _top_rings(where, tri, height, p2):
    """The outline of the top face: the facets whose three vertices lie at the largest ``height``
    (facet vertices' extents along the axis, (3 T,)), each turned counter-clockwise in the plane
    (``p2``: (3 T, 2) projected vertices), and their boundary edges (those no other top facet runs
    back along) chained into closed rings, holes included.  Vertices are the same when their 3-D
    coordinates are."""
    size = float(np.ptp(p2, axis=0).max())
    top = height.max()
    at_top = (np.abs(height - top) <= COORD_REL_NOISE * max(size, abs(top))).reshape(-1, 3).all(axis=1)
    _, vid = np.unique(tri.reshape(-1, 3), axis=0, return_inverse=True)
    vid = vid.reshape(-1, 3)
    xy = {}
    edges = set()
    for t in np.flatnonzero(at_top):
        ids, q = vid[t], p2[3 * t:3 * t + 3]
        turn = (q[1, 0] - q[0, 0]) * (q[2, 1] - q[0, 1]) - (q[1, 1] - q[0, 1]) * (q[2, 0] - q[0, 0])
        if turn == 0:
            continue
        ids = ids if turn > 0 else ids[::-1]
        for k in range(3):
            xy[int(vid[t][k])] = q[k]
            edge = (int(ids[k]), int(ids[(k + 1) % 3]))
            if edge[::-1] in edges:
                edges.discard(edge[::-1])  # an inner edge: both facets run along it
            else:
                edges.add(edge)
    after = {}
    for a, b in edges:
        if a in after:
            raise SqueezeRollError(f"{where}: the top face's boundary meets itself at a vertex "
                                   f"({xy[a][0]:.6g}, {xy[a][1]:.6g}); an extruded part's outline must be simple rings.")
        after[a] = b
    rings = []
    while after:
        start, ring = next(iter(after)), []
        a = start
        while a in after:
            ring.append(xy[a])
            a = after.pop(a)
        if a != start:
            raise SqueezeRollError(f"{where}: the top face's boundary does not close into rings; is the mesh "
                                   f"watertight?")
        rings.append(np.array(ring))
    if not rings:
        raise SqueezeRollError(f"{where}: the STL has no top face (no facet lies flat at the top along the "
                               f"extrusion axis).")
    return rings
