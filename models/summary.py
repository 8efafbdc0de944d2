"""A part and its mechanics as plain JSON data (what a report's report.json shows of them):
lengths in part units, angles in rad (and deg where named so)."""
import math

import numpy as np

from squeezeroll.models.hull import signed_area
from squeezeroll.models.symmetry import hull_symmetry_order, mechanical_symmetry_order


#: Edge directions are rounded to this many decimals of a degree (an edge along x reads 0, not -1.6e-14).
DIRECTION_DECIMALS = 9


def part_summary(part, mech):
    """The part as JSON data: name, units, source, vertices, hull (and which input vertices it
    keeps), each edge's length (part units) and direction (deg, from +x), perimeter, the part's
    own area and centre of mass (its outline: holes out) and the hull's area (part units^2, part
    units), thickness, density and the loader's notes."""
    V = part.hull
    edges = []
    for i in range(len(V)):
        d = V[(i + 1) % len(V)] - V[i]
        edges.append({"edge": i, "from_vertex": i, "to_vertex": (i + 1) % len(V), "length": float(np.hypot(*d)),
                      "direction_deg": round(float(np.degrees(np.arctan2(d[1], d[0]))), DIRECTION_DECIMALS) + 0.0})
    moments = part.moments
    return {"name": part.name, "units": part.units, "source": part.source, "vertices": part.vertices.tolist(),
            "hull": V.tolist(), "hull_index": [int(i) for i in part.hull_index], "edges": edges,
            "perimeter": mech.perimeter, "area": moments.area, "hull_area": signed_area(V),
            "centre_of_mass": moments.centroid.tolist(), "rings": len(part.rings), "thickness": part.thickness,
            "density_kg_m3": part.density_kg_m3, "notes": list(part.notes)}


def mechanics_summary(part, mech, stroke):
    """The mechanics as JSON data: X_rev and the stroke (part units), the symmetry orders, every
    edge orientation (theta rad and deg, [e, j], stable or not, jaw distance, the state it
    squeezes to), every state with its roll thresholds within +-stroke, and the maxima of d."""
    stable = set(mech.state_edge.tolist())
    return {
        "X_rev": mech.X_rev, "stroke": stroke,
        "symmetry_order": int(hull_symmetry_order(part.hull)),
        "mechanical_symmetry_order": int(mechanical_symmetry_order(mech)),
        "edge_orientations": [{"index": k, "theta": float(t), "theta_deg": float(np.degrees(t)), "edge": e, "jaw": j,
                               "stable": k in stable, "jaw_distance": float(mech.jaw_distance(t)),
                               "squeezes_to": int(mech.edge_orientation_base[k])}
                              for k, (t, (e, j)) in enumerate(zip(mech.edge_theta, mech.edge_orientation_label))],
        "states": [{"id": s, "theta": float(t), "theta_deg": float(np.degrees(t)), "edge": e, "jaw": j,
                    "jaw_distance": float(mech.jaw_distance(t)),
                    "thresholds_positive": mech.thresholds(t, 0.0, stroke).tolist(),
                    "thresholds_negative": mech.thresholds(t, -stroke, 0.0).tolist()[::-1]}
                   for s, (t, (e, j)) in enumerate(zip(mech.state_theta, mech.state_label))],
        "maxima": [{"theta": float(np.mod(t, 2 * math.pi)), "jaw_distance": float(mech.jaw_distance(t))}
                   for t in mech.max_theta],
    }
