"""What the independent checker (verify/checker.py) reads, and how strictly: the certificate's schema
(every field it reads has one type and range; unknown names, spellings and versions are malformed,
never defaulted), the part's exact convex hull and metres per unit, and the plan file the
certificate names.  Standard library and python-flint only, as the checker.
"""
import hashlib
import json
import math
from fractions import Fraction
from pathlib import Path

from flint import fmpq

#: The certificates the checker reads (verify/certificate.py writes them) and their evidence.
SCHEMA = "squeezeroll.certificate/2"
EVIDENCE_SCHEMA = "squeezeroll.evidence/1"
PLAN_SCHEMA = "squeezeroll.plan/1"
#: Metres per unit of each unit a part file may declare, in its canonical spelling.
METRES_PER_UNIT = {"nm": 1e-9, "um": 1e-6, "mm": 1e-3, "cm": 1e-2, "m": 1.0, "mil": 25.4e-6, "in": 25.4e-3}
VERDICTS = ("orients", "records", "friction", "margin", "vertex_tolerance")
#: models/hull.py REL_TOL: the tool drops hull vertices within this fraction of the part's size
#: (its bounding-box diagonal) of their neighbours' line, or of another vertex.
HULL_REL = 1e-11


class Malformed(Exception):
    """A certificate that is not one (exit 2): the message names the field, what it must be, and what it is."""


class Refuted(Exception):
    """A claim that is false (exit 1)."""


class Undecided(Exception):
    """A claim the checker cannot decide (exit 1, named)."""


def Q(value):
    """A float (or int) as the exact rational it is."""
    return fmpq(*Fraction(value).as_integer_ratio())


def cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


# --------------------------------------------------------------------------- the schema
def _leaf(want, test):
    return ("leaf", want, test)


def _number(v):  # (JSON's types only: a bool is not a number, NaN - NaN and inf - inf are not 0)
    return type(v) is int or (type(v) is float and v - v == 0.0)


def _integer(v):
    return type(v) is int


ANY = _leaf("anything", lambda v: True)
NUM = _leaf("a finite number", _number)
NONNEG = _leaf("a finite number >= 0", lambda v: _number(v) and v >= 0)
POS = _leaf("a finite number > 0", lambda v: _number(v) and v > 0)
NAT = _leaf("an integer >= 0", lambda v: type(v) is int and v >= 0)
ORDER = _leaf("an integer >= 2", lambda v: _integer(v) and v >= 2)
STR = _leaf("a string", lambda v: isinstance(v, str))
BOOL = _leaf("true or false", lambda v: isinstance(v, bool))
SHA = _leaf("64 hexadecimal digits", lambda v: isinstance(v, str) and len(v) == 64 and all(c in "0123456789abcdef" for c in v))


def _one_of(*values):
    return _leaf(f"one of {', '.join(map(repr, values))}", lambda v: isinstance(v, str) and v in values)


def _null(spec):
    return ("null", spec)


def _list(spec, length=None):
    return ("list", spec, length)


def _tagged(key, cases):
    """A dict whose ``key`` names which of ``cases`` (dict specs) it is."""
    return ("tagged", key, cases)


def _either(*specs):
    return ("either", specs)


PAIR = _list(NUM, 2)
LABEL = _list(NAT, 2)
OPERATION = _tagged("op", {"squeeze": {"op": ANY}, "roll": {"op": ANY, "x": NUM, "cell?": PAIR}})
VERDICT = {"judged": BOOL, "holds": _null(BOOL), "reasons": _list(STR)}
INERTIA = {"mass_kg": NONNEG, "com_P": PAIR, "jaw_mass_kg": NONNEG, "preload_N": POS, "landing_time_s": POS,
           "length_unit_m": POS}
BOUND = {"vertex_error": NONNEG, "etch_bias": NONNEG, "jaw_tilt_rad": NONNEG, "jaw_error": NONNEG}
AXIS = {"guaranteed": NONNEG, "pose_within_rad": _null(NONNEG), "holds_open": ANY, "with": BOUND, "method": ANY,
        "breaking": ANY, "guaranteed_over_breaking?": ANY, "cells?": _list(PAIR)}
TOLERANCE = {
    "vertex_tolerance_guaranteed": NONNEG, "jaw_error": NONNEG, "method": ANY, "pose_within_rad": _null(NONNEG),
    "marginal_states": ANY, "weakest_event": ANY, "tradeoff": ANY, "tilt_tradeoff": ANY, "etch_bias_guaranteed": NONNEG,
    "etch_bias": AXIS, "jaw_tilt_guaranteed_rad": NONNEG, "jaw_tilt": AXIS, "statement": ANY, "breaking_searched": BOOL,
    "breaking_part": ANY, "guaranteed_over_breaking?": ANY, "sampled?": ANY,
    "checked?": {**BOUND, "class_from": _one_of("the configuration", "the plan (planned for it)"),
                 "verdict": _one_of("proven", "refuted", "not proven"), "pose_within_rad?": NONNEG,
                 "cells?": _list(PAIR)}}
FRICTION = {"preload_N": POS, "gravity": PAIR, "adhesion_N": NONNEG, "mu_cap": POS, "rel_tol": POS,
            "interior_samples": NAT, "refine": BOOL, "solver": _one_of("drake", "cvxpy")}
CONFIG = {"mu_available": _null(POS), "margin_required": _null(POS), "friction": FRICTION,
          "vertex_tolerance": _null(POS), "etch_bias": _null(POS), "jaw_tilt_rad": _null(POS), "jaw_error": NONNEG,
          "tolerance_samples": NAT, "any_samples": NAT, "seed": _leaf("an integer", _integer)}
ROLL_FROM = {"from": _either(NAT, LABEL), "phases": _list(LABEL), "cell": PAIR, "end_state": NAT}
EVIDENCE = {
    "schema": _one_of(EVIDENCE_SCHEMA), "states": _list(LABEL), "basins": _list(PAIR),
    "operations": _list(_tagged("op", {"squeeze": {"op": ANY}, "roll": {"op": ANY, "x": NUM, "from": _list(ROLL_FROM)}})),
    "goal_states": _list(NAT), "min_well_depth": NONNEG,
    "loads": {"thickness": POS, "density_kg_m3": POS, "length_unit_m": POS, "outline": _list(_list(NAT))}}
PER_STATE = {"state": _either(NAT, STR), "theta": NUM, "mu_required": _null(NONNEG), "theta_worst": ANY,
             "achievable": BOOL, "mu_closed_form?": NONNEG, "forces?": ANY}
DYNAMIC = {"mu_static": NONNEG, "mu_dynamic": NONNEG, "mu_physical": NONNEG, "mu_simulated": NONNEG,
           "rolls": _list({"operation": NAT, "x": NUM, "peak_speed": NONNEG, "mu_static": NONNEG, "mu_physical": NONNEG,
                           "mu_simulated": NONNEG, "theta_worst": ANY, "landing_speeds": _list(_list(NUM, 4))}),
           "inertia": {"physical": INERTIA, "simulated": INERTIA}}
CERTIFICATE = {
    "schema": _one_of(SCHEMA), "generator": ANY,
    "plan": {"path": _null(STR), "sha256": _null(SHA), "paper_notation": STR, "start": _one_of("any", "edges"),
             "length": NAT, "operations": _list(OPERATION)},
    "part": {"name": STR, "sha256": SHA, "units": _one_of(*METRES_PER_UNIT), "vertices": _list(PAIR),
             "hull": _list(PAIR), "rings?": _list(NAT)},
    "certified": BOOL, "certified_for": _list(_one_of(*VERDICTS)), "not_judged": _list(_one_of(*VERDICTS)),
    "verdicts": {name: VERDICT for name in VERDICTS}, "final_states": _list(NAT), "goal_states": _list(NAT),
    "mechanical_symmetry_order": ORDER, "replay": {"starts": NAT, "sets": _list(_list(NAT))},
    "jaw_error_margin": _null(NONNEG), "margin_resolution": NONNEG, "margin_required": _null(POS),
    "mu_available": _null(POS), "mu_required": _null(NONNEG), "mu_required_dynamic": _null(NONNEG),
    "dynamic": _null(DYNAMIC),
    "rolls": _list({"operation": NAT, "x": NUM, "mu_required": _null(NONNEG), "per_state": _list(PER_STATE)}),
    "vertex_tolerance": _null(TOLERANCE), "vertex_tolerance_guaranteed": _null(NONNEG),
    "wells": {"shallowest_depth": NONNEG, "state": NAT, "label": LABEL, "relative_to_diameter": NONNEG, "shallow": BOOL,
              "min_well_depth": NONNEG, "depths": _list(NUM)},
    "reasons": _list(STR), "config": CONFIG, "scene": ANY, "evidence": EVIDENCE, "time_s": ANY}


#: The plan file's fields the checker reads ("*": it has others, not read).
PLAN = {"*": ANY, "schema": _one_of(PLAN_SCHEMA), "start": _one_of("any", "edges"), "operations": _list(OPERATION),
        "part": {"*": ANY, "units": STR, "vertices": _list(PAIR), "thickness?": POS, "density?": POS},
        "sets": _list(_list(NAT)), "final_states": _list(NAT), "length": NAT, "rolls": NAT,
        "jaw_error_margin": _null(NUM), "total_travel": NUM, "X_rev": NUM, "mechanical_symmetry_order?": ORDER,
        "reaches_one_class?": BOOL, "paper_notation": STR, "min_well_depth?": NONNEG, "tolerance_class?": _null(BOUND),
        "states": _list({"*": ANY, "theta": NUM, "edge": NAT, "jaw": NAT})}


def _given(v):
    text = json.dumps(v) if not isinstance(v, float) or math.isfinite(v) else repr(v)
    return text if len(text) <= 60 else text[:57] + "..."


def _problem(value, spec, at):
    """None when ``value`` meets ``spec``, else (field, what it must be, the value)."""
    if isinstance(spec, dict):
        if not isinstance(value, dict):
            return at, "an object", value
        keys = {k.rstrip("?"): k.endswith("?") for k in spec if k != "*"}
        for k in value:
            if k not in keys and "*" not in spec:
                return f"{at}.{k}", f"no field of that name (the fields: {', '.join(keys)})", value[k]
        for k, optional in keys.items():
            if k not in value:
                if optional:
                    continue
                return f"{at}.{k}", "present", "nothing"
            got = _problem(value[k], spec[k + "?" * optional], f"{at}.{k}")
            if got:
                return got
        return None
    kind = spec[0]
    if kind == "leaf":
        return None if spec[2](value) else (at, spec[1], value)
    if kind == "null":
        return None if value is None else _problem(value, spec[1], at)
    if kind == "list":
        if not isinstance(value, list) or (spec[2] is not None and len(value) != spec[2]):
            return at, "a list" + (f" of {spec[2]}" if spec[2] else ""), value
        for i, item in enumerate(value):
            got = _problem(item, spec[1], f"{at}[{i}]")
            if got:
                return got
        return None
    if kind == "tagged":
        tag = value.get(spec[1]) if isinstance(value, dict) else None
        if not isinstance(tag, str) or tag not in spec[2]:
            return f"{at}.{spec[1]}", f"one of {', '.join(map(repr, spec[2]))}", tag
        return _problem(value, spec[2][tag], at)
    for option in spec[1]:  # either
        if _problem(value, option, at) is None:
            return None
    return at, " or ".join(o[1] if o[0] == "leaf" else "a list" for o in spec[1]), value


def _compiled(spec):
    """A predicate for ``spec`` that says only whether a value meets it (``_problem`` then says where not):
    one closure per node of the spec, built once."""
    if isinstance(spec, dict):
        star = "*" in spec
        allowed = {k.rstrip("?") for k in spec if k != "*"}
        required = {k for k in spec if k != "*" and not k.endswith("?")}
        must = [(k, _compiled(t)) for k, t in spec.items() if k in required and t is not ANY]
        may = [(k.rstrip("?"), _compiled(t)) for k, t in spec.items() if k.endswith("?") and t is not ANY]

        def meets(v):
            if type(v) is not dict or not (star or v.keys() <= allowed) or not required <= v.keys():
                return False
            for k, test in must:
                if not test(v[k]):
                    return False
            for k, test in may:
                if k in v and not test(v[k]):
                    return False
            return True
        return meets
    kind = spec[0]
    if kind == "leaf":
        return spec[2]
    if kind == "null":
        inner = _compiled(spec[1])
        return lambda v: v is None or inner(v)
    if kind == "list":
        inner, n = _compiled(spec[1]), spec[2]

        def meets(v):
            if type(v) is not list or (n is not None and len(v) != n):
                return False
            for item in v:
                if not inner(item):
                    return False
            return True
        return meets
    if kind == "tagged":
        key, cases = spec[1], {tag: _compiled(case) for tag, case in spec[2].items()}
        return lambda v: isinstance(v, dict) and isinstance(v.get(key), str) and v[key] in cases and cases[v[key]](v)
    options = [_compiled(o) for o in spec[1]]
    return lambda v: any(test(v) for test in options)


_CERTIFICATE, _PLAN = _compiled(CERTIFICATE), _compiled(PLAN)


def validate(cert):
    """Raise Malformed naming the first field of ``cert`` that is missing, unknown or of the wrong type or range."""
    if not isinstance(cert, dict):
        raise Malformed(f"the certificate must be a JSON object; given {type(cert).__name__}")
    got = None if _CERTIFICATE(cert) else _problem(cert, CERTIFICATE, "")
    if got:
        field, want, value = got
        raise Malformed(f"{field.lstrip('.')}: must be {want}; given {_given(value) if value != 'nothing' else 'nothing'}")


# --------------------------------------------------------------------------- the part
def exact_hull(points):
    """The convex hull of ``points`` (float pairs) in exact rationals, by the monotone chain (O(n log n)):
    the vertices counter-clockwise from the one with the smallest x, then y, collinear points dropped."""
    P = sorted({(Q(x), Q(y)) for x, y in points})
    if len(P) < 3:
        return P

    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and cross((out[-1][0] - out[-2][0], out[-1][1] - out[-2][1]),
                                          (p[0] - out[-2][0], p[1] - out[-2][1])) <= 0:
                out.pop()
            out.append(p)
        return out[:-1]
    return half(P) + half(P[::-1])


def hull_against_exact(vertices, hull):
    """None when ``hull`` is the exact convex hull of ``vertices``; a note when it leaves out only
    exact hull vertices within HULL_REL of the part's size of its edges (the tool's duplicate and
    collinear tolerance); else Refuted naming part.hull."""
    exact, said = exact_hull(vertices), [(Q(x), Q(y)) for x, y in hull]
    if said == exact:
        return None
    xs, ys = [p[0] for p in exact], [p[1] for p in exact]
    tol2 = Q(HULL_REL) ** 2 * ((max(xs) - min(xs)) ** 2 + (max(ys) - min(ys)) ** 2)
    at = {p: i for i, p in enumerate(exact)}
    idx = [at.get(p) for p in said]
    if len(said) >= 3 and None not in idx and idx[0] == 0 and idx == sorted(idx):
        left_out = 0
        for a, b in zip(idx, idx[1:] + [len(exact)]):
            A, B = exact[a], exact[b % len(exact)]
            ab = (B[0] - A[0], B[1] - A[1])
            near = [cross(ab, (p[0] - A[0], p[1] - A[1])) ** 2 <= tol2 * (ab[0] ** 2 + ab[1] ** 2) for p in exact[a + 1:b]]
            if not all(near):  # (its distance to the line A B, squared, against the tolerance's)
                break
            left_out += len(near)
        else:
            return (f"part.hull leaves out {left_out} of the exact hull's {len(exact)} vertices, each within "
                    f"{HULL_REL:g} of the part's size of a recorded edge (the tool's tolerance): the mechanics are "
                    f"the recorded hull's")
    raise Refuted(f"part.hull ({len(said)} vertices) is not the convex hull of part.vertices ({len(exact)} vertices, "
                  f"in exact arithmetic)")


def part_sha256(part):
    """The part's fingerprint: sha256 of its units, vertices and (when the outline has several) its
    rings' sizes, as the tool writes them."""
    rings = {"rings": part["rings"]} if len(part.get("rings", ())) > 1 else {}
    text = json.dumps({"units": part["units"], "vertices": part["vertices"], **rings}, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def outline_rings(part):
    """The outline's rings (lists of exact points, part units, part frame): the vertices one ring after
    another (``part.rings``: their sizes; one ring when absent), a repeated vertex dropped."""
    P, sizes, out, first = [(Q(x), Q(y)) for x, y in part["vertices"]], part.get("rings") or [len(part["vertices"])], [], 0
    if sum(sizes) != len(P):
        raise Refuted(f"part.rings: the ring sizes {sizes} do not add up to the {len(P)} vertices")
    for k in sizes:
        ring = P[first:first + k]
        first += k
        out.append([q for i, q in enumerate(ring) if q != ring[i - 1]] or ring[:1])
    return out


def _on_segment(q, a, b):
    cross = (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])
    return cross == 0 and min(a[0], b[0]) <= q[0] <= max(a[0], b[0]) and min(a[1], b[1]) <= q[1] <= max(a[1], b[1])


def _encloses(outer, ring):
    """Whether ring ``outer`` encloses ``ring`` (rings that do not cross): its first vertex off outer's
    boundary lies inside outer, by exact ray casting."""
    edges = [(outer[i - 1], outer[i]) for i in range(len(outer))]
    for q in ring:
        if any(_on_segment(q, a, b) for a, b in edges):
            continue
        crossings = sum(1 for a, b in edges if (a[1] > q[1]) != (b[1] > q[1])
                        and a[0] + (q[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]) > q[0])
        return crossings % 2 == 1
    return False


def ring_sums(ring):
    """(twice the signed area, [twice 3 x the first moments]) of a ring of exact points, by the
    shoelace sums (counter-clockwise positive): area = t / 2, centroid = m / (3 t)."""
    cr = [ring[i - 1][0] * ring[i][1] - ring[i][0] * ring[i - 1][1] for i in range(len(ring))]
    return sum(cr, Q(0)), [sum(((ring[i][c] + ring[i - 1][c]) * cr[i] for i in range(len(ring))), Q(0)) for c in (0, 1)]


def outline_moments(rings):
    """(area, centroid) of the outline (exact, part units^2 and part units, part frame) by the even-odd
    rule: a ring inside an odd number of others is a hole.  Rings are trusted not to cross (the loader
    refuses outlines that do)."""
    area, first = Q(0), [Q(0), Q(0)]
    for r, ring in enumerate(rings):
        hole = sum(_encloses(other, ring) for s, other in enumerate(rings) if s != r) % 2 == 1
        twice, moments = ring_sums(ring)
        sign = -1 if (twice > 0) == hole else 1
        area += sign * twice / 2
        first = [first[c] + sign * moments[c] for c in (0, 1)]
    if not area > 0:
        raise Refuted(f"part.vertices: the outline has no area (its signed area by the even-odd rule is {float(area)})")
    return area, [m / (6 * area) for m in first]


# --------------------------------------------------------------------------- the plan file
def plan_file(cert, folder):
    """(plan dict or None, a line naming what was not checked or None) of the plan file the certificate
    names: found beside the certificate (``folder``) or from the working folder, with the recorded
    sha256; Refuted when the file found is another; None when the certificate names no file or it is
    not found (the certificate's copy of the operations is then what is checked, and said so)."""
    path, sha = cert["plan"]["path"], cert["plan"]["sha256"]
    if path is None or sha is None:
        if (path is None) != (sha is None):
            raise Refuted(f"plan.path {path!r} and plan.sha256 {sha!r}: one without the other")
        return None, "the certificate names no plan file: the operations are its own copy"
    places = [Path(path)] if Path(path).is_absolute() else \
        ([Path(folder) / path] if folder is not None else []) + [Path(path)]
    found = [p for p in places if p.is_file()]
    if not found:
        return None, f"the plan file {path} is not found: the operations are the certificate's own copy"
    for p in found:
        data = p.read_bytes()
        if hashlib.sha256(data).hexdigest() == sha:
            try:
                plan = json.loads(data)
            except ValueError as exc:
                raise Malformed(f"{p}: not JSON ({exc})") from None
            got = None if _PLAN(plan) else _problem(plan, PLAN, "")
            if got:
                raise Malformed(f"the plan file {p}: {got[0].lstrip('.')}: must be {got[1]}; given {_given(got[2])}")
            return plan, None
    raise Refuted(f"plan.sha256: the plan file {found[0]} has sha256 {hashlib.sha256(found[0].read_bytes()).hexdigest()}, "
                  f"the certificate says {sha}")


def bind_plan(cert, plan):
    """Refuted unless the certificate's copy of what the plan file says (the part, its loads, the start,
    the operations, the least well depth) is the file's."""
    part, ev = plan["part"], cert["evidence"]
    pairs = [("part.vertices", cert["part"]["vertices"], part["vertices"]),
             ("part.units", cert["part"]["units"], part["units"]),
             ("plan.start", cert["plan"]["start"], plan["start"]),
             ("plan.operations", cert["plan"]["operations"], plan["operations"]),
             ("evidence.min_well_depth", ev["min_well_depth"], plan_field(plan, "min_well_depth"))]
    pairs += [(f"evidence.loads.{key}", ev["loads"][key], part[name])
              for key, name in (("thickness", "thickness"), ("density_kg_m3", "density")) if name in part]
    for field, said, true in pairs:
        if said != true:
            raise Refuted(f"{field}: the certificate says {_given(said)}, the plan file says {_given(true)}")
    return plan_field(plan, "tolerance_class")


#: What a plan file means by leaving out an optional field (planner/plan_file.py read_plan).
PLAN_DEFAULTS = {"min_well_depth": 0.0, "tolerance_class": None, "reaches_one_class": True, "mechanical_symmetry_order": 2}


def plan_field(plan, key):
    """A field of the plan file, or what the plan file format means by its absence."""
    return plan[key] if key in plan else PLAN_DEFAULTS[key]
