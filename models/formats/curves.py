"""Curves of drawings (SVG paths, arcs and Béziers; DXF arcs, bulges, circles, ellipses and
splines) flattened to polygons by one rule: ezdxf's path flattening with a chord error of
``CHORD_ERROR_REL`` x the drawing's size (the diagonal of the bounding box of its control
points).

The rule: a curve is held as cubic and quadratic Béziers (ezdxf.path.Path); circular and
elliptical arcs become Béziers of at most 45 degrees, whose distance from the arc is at most
4.2e-6 x its radius (the classic error of a cubic quarter arc is 2.7e-4 r and falls with the
sixth power of the angle).  ``Path.flattening(d)`` then subdivides each Bézier until the curve
lies within d of the chord at the chord's midpoint.  The polygon's vertices lie on the Bézier
form; the outline is within about d of the true curve.

What the mechanics then sees is the convex hull of that polygon: a rounded corner of radius r
becomes a fan of short edges (about sqrt(8 r / d) of them per quarter turn), each an edge
orientation of its own whose states are unstable unless r is large; the part's width function
is exact for the polygon and within d of the true outline's.
"""
import numpy as np

#: Chord error of flattened curves, relative to the drawing's size.
CHORD_ERROR_REL = 1e-3
#: Least number of Bézier pieces per full ellipse (ezdxf's ``segments``): 12 keeps arcs' pieces <= 30 degrees.
ARC_SEGMENTS = 12


def drawing_size(paths):
    """Diagonal of the bounding box of every control point of ``paths`` (ezdxf.path.Path), or 0."""
    pts = [np.array([(v.x, v.y) for v in p.control_vertices()]) for p in paths]
    pts = [q for q in pts if len(q)]
    if not pts:
        return 0.0
    allp = np.concatenate(pts)
    return float(np.linalg.norm(np.ptp(allp, axis=0)))


def flatten(path, distance):
    """(k, 2) points of ``path`` (ezdxf.path.Path) with chord error ``distance`` (its units), from
    its start to its end (a closed path ends where it starts)."""
    return np.array([(v.x, v.y) for v in path.flattening(distance)], dtype=float).reshape(-1, 2)
