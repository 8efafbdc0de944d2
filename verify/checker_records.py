"""The independent checker's (verify/checker.py) account of what a certificate records about itself:
its verdicts, its configuration and its figures, each compared with what the checker derived; and
the list of what it trusts, which docs/checker.md shows.  Standard library and python-flint only.
"""
import functools

from flint import arb

from squeezeroll.verify.checker_input import METRES_PER_UNIT, PLAN_DEFAULTS, VERDICTS, Q, Refuted, plan_field, ring_sums

#: The certificate's own numbers (margins, thresholds, basins, written in floating point) must
#: agree with the rigorous ones to this fraction of X_rev (their round-off is near 1e-15).
AGREE_REL = 1e-11
#: certify's need per roll and start (``rolls[].per_state[].mu_required``) is Drake's bound, which
#: exceeds the exact two-force need by about its bisection's relative width (5e-7): they agree to this.
MU_RECORD_REL = 1e-5
#: certify's closed form (``mu_closed_form``) is the two-force need in floating point.
CLOSED_FORM_REL = 1e-9
#: models/symmetry.py MARGIN_RESOLUTION_REL: the least margin the tool resolves, a fraction of X_rev.
MARGIN_RESOLUTION_REL = 2e-9
#: What the checker takes as given, by field, and why (docs/checker.md lists the same).
TRUSTED = {
    "part.vertices": "the drawing itself: every other fact is derived from it (part.sha256 binds it to part.units)",
    "part.units": "the drawing's declared unit (in part.sha256); metres per unit from the checker's own table",
    "part.rings": "the sizes of the outline's rings (in part.sha256 when several); that rings do not cross is the "
                  "loader's check, and holes follow by the even-odd rule",
    "plan.operations[].x": "the commands of the plan (bound to the plan file by plan.sha256 when it is found)",
    "plan.start": "the plan's start convention (bound to the plan file when it is found)",
    "config": "the question asked: mu, the required margin, the loads, the tolerance class, the samples",
    "evidence.min_well_depth": "the plan's least reliable well depth (bound to the plan file when it is found)",
    "evidence.loads.thickness": "the part's thickness (not in part.sha256; bound to the plan file when it is found)",
    "evidence.loads.density_kg_m3": "the part's density (not in part.sha256; bound to the plan file when it is found)",
    "dynamic.rolls[].landing_speeds[][1]": "the trajectory's jaw speed at each landing (the trajectory is not in the "
                                           "certificate)",
    "dynamic.rolls[].peak_speed": "the trajectory's peak jaw speed",
    "dynamic.inertia.physical.jaw_mass_kg": "the gripper's jaw, not in the certificate",
    "dynamic.inertia.physical.landing_time_s": "the landing model's time",
    "dynamic.inertia.physical.preload_N": "the trajectory's grip force",
    "dynamic.inertia.simulated": "the Drake scene's scaled inertia (models/drake/scene.py)",
}
#: What the checker does not decide, by field, and why.
NOT_CHECKED = {
    "generator": "which tool wrote it",
    "time_s": "how long certify took",
    "scene": "the Drake scene's internal scale, used by no claim",
    "part.name": "a name",
    "rolls[].per_state[].theta_worst": "where in the roll the need peaks (the need itself is derived)",
    "rolls[].per_state[].forces": "Drake's contact forces (the need is derived without them)",
    "dynamic.rolls[].theta_worst": "where in the roll the need at speed peaks (the need itself is derived)",
    "vertex_tolerance (maximality, trade-off curves, breaking members, statement, sampled)": "that each tolerance is "
        "the largest provable, and certify's search for breaking members: each claimed guarantee is re-proven",
    "rolls[].per_state[].mu_required (under gravity or adhesion)": "checked to be at least the need found inside the "
        "roll's phases, and at most mu when friction is judged; not that it is the supremum",
    "the plan file's symmetry_order, oriented_up_to, objective, objective_values, stroke, roll_set, tie_break_exact, "
    "linear": "how and for what the plan was searched, and its words; its sets, final states, margin, travel, states "
              "and X_rev are derived",
}
#: models/rollsets.py ROUNDING_REL: a plan may claim a margin up to this fraction of X_rev above the replay's.
ROUNDING_REL = 1e-12


def agree(said, true, scale, what):
    """Refuted unless the float ``said`` is the ball ``true`` to AGREE_REL of ``scale``."""
    if not abs(arb(said) - true).mid() <= AGREE_REL * float(scale):  # (NaN fails too)
        raise Refuted(f"{what}: the certificate says {said}, the checker derives {num(true)}")


def num(ball):
    """A ball's midpoint (or a rational) to 9 significant digits, for people.  The checker keeps its own
    formatter rather than models.numbers.fmt: it imports only the standard library, python-flint and its own
    modules (verify/checker*.py), so that it shares no code with the tool it checks."""
    return f"{float(arb(ball).mid()):.9g}"


def ball(b):
    """A ball as its midpoint and radius, for people: what a comparison could not decide."""
    b = arb(b)
    return f"{float(b.mid()):.12g} +/- {float(b.rad()):.2g}"


def judged_class(cert, plan_class, notes):
    """The tolerance class judged (a bound dict), from the configuration, or from the plan file's class
    (``plan_class``; False: the plan file was not read); None: none.  Refuted when the record differs;
    what it takes from the record is added to ``notes``."""
    config, tol = cert["config"], cert["vertex_tolerance"]
    given = {k: config[c] for k, c in (("vertex_error", "vertex_tolerance"), ("etch_bias", "etch_bias"),
                                       ("jaw_tilt_rad", "jaw_tilt_rad"))}
    checked = None if tol is None else tol.get("checked")
    if tol is None:
        if any(v is not None for v in given.values()):
            raise Refuted("vertex_tolerance: a tolerance class is configured but none is recorded")
        return None
    if any(v is not None for v in given.values()):
        bound, source = {**{k: v or 0.0 for k, v in given.items()}, "jaw_error": config["jaw_error"]}, "the configuration"
    elif plan_class:
        bound = {k: plan_class.get(k, 0.0) for k in ("vertex_error", "etch_bias", "jaw_tilt_rad", "jaw_error")}
        bound["jaw_error"] = config["jaw_error"] or bound["jaw_error"]
        source = "the plan (planned for it)"
    elif plan_class is False and checked is not None and checked["class_from"] == "the plan (planned for it)":
        bound, source = {k: checked[k] for k in ("vertex_error", "etch_bias", "jaw_tilt_rad", "jaw_error")}, checked["class_from"]
        notes.append("trusted: the class the plan was planned for is the certificate's record of it (no plan file read)")
    else:
        bound = source = None
    if bound is None:
        if checked is not None:
            raise Refuted("vertex_tolerance.checked: a class is recorded as judged, but none is configured or planned for")
        if tol["jaw_error"] != config["jaw_error"]:  # (the guarantees are at the configured jaw error)
            raise Refuted(f"vertex_tolerance.jaw_error: the certificate says {tol['jaw_error']}, the configuration "
                          f"{config['jaw_error']}")
        return None
    if checked is None:
        raise Refuted(f"vertex_tolerance.checked: the class {bound} from {source} is judged, but not recorded")
    for key, value in bound.items():
        if checked[key] != value:
            raise Refuted(f"vertex_tolerance.checked.{key}: the certificate says {checked[key]}, {source} says {value}")
    if checked["class_from"] != source:
        raise Refuted(f"vertex_tolerance.checked.class_from: the certificate says {checked['class_from']!r}, it is {source!r}")
    if tol["jaw_error"] != bound["jaw_error"]:  # (the guarantees are at the judged class's jaw error)
        raise Refuted(f"vertex_tolerance.jaw_error: the certificate says {tol['jaw_error']}, {source} {bound['jaw_error']}")
    return bound


def verdicts(cert, judged):
    """Refuted unless every recorded verdict is the checker's: each judged one holds (every claim was
    derived true before this is called), the rest are not judged, and the summary fields agree."""
    if not cert["verdicts"]["records"]["holds"] and cert["verdicts"]["records"]["judged"]:
        return [f"records: certify found a record of the plan file false ({'; '.join(cert['verdicts']['records']['reasons'][:2])})"]
    for name in VERDICTS:
        v, want = cert["verdicts"][name], judged[name]
        true = {"judged": want, "holds": True if want else None, "reasons": []}
        for key in ("judged", "holds", "reasons"):
            if v[key] != true[key]:
                raise Refuted(f"verdicts.{name}.{key}: the certificate says {v[key]}, the checker derives {true[key]}")
    tol = cert["vertex_tolerance"]
    if judged["vertex_tolerance"] and tol["checked"]["verdict"] != "proven":
        raise Refuted(f"vertex_tolerance.checked.verdict: the certificate says {tol['checked']['verdict']!r}, "
                      f"the checker proves the class")
    summary = {"certified": True, "certified_for": [n for n in VERDICTS if judged[n]],
               "not_judged": [n for n in VERDICTS if not judged[n]], "reasons": []}
    for key, true in summary.items():
        if cert[key] != true:
            raise Refuted(f"{key}: the certificate says {cert[key]}, the checker derives {true}")
    return []


def configuration(cert):
    """Refuted unless the top-level copies of the configuration are the configuration's."""
    for key in ("mu_available", "margin_required"):
        if cert[key] != cert["config"][key]:
            raise Refuted(f"{key}: the certificate says {cert[key]}, its config says {cert['config'][key]}")


def plan_records(plan, cert, h, sets, margin):
    """Refuted unless what the plan file says of itself (its sets, final states, counts, margin, travel, states,
    X_rev, symmetry order, notation) is what the checker derived; a plan file that orients says it does."""
    ops, X = plan["operations"], h.X_rev
    states = [[s["edge"], s["jaw"]] for s in plan["states"]]
    exact = {"sets": sets if ops else [], "final_states": sets[-1], "length": len(ops), "rolls": sum(op["op"] == "roll" for op in ops),
             "reaches_one_class": True, "mechanical_symmetry_order": cert["mechanical_symmetry_order"],
             "paper_notation": cert["plan"]["paper_notation"], "states": [h.label[k] for k in h.states]}
    for key, true in exact.items():
        said = states if key == "states" else plan_field(plan, key) if key in PLAN_DEFAULTS else plan[key]
        if said != true:
            raise Refuted(f"the plan file's {key}: it says {said}, the checker derives {true}")
    for i, (s, k) in enumerate(zip(plan["states"], h.states)):
        agree(s["theta"], h.theta[k], 1, f"the plan file's states[{i}].theta")
    agree(plan["X_rev"], X, X.mid(), "the plan file's X_rev")
    travel = functools.reduce(lambda a, b: a + b, [abs(Q(op["x"])) for op in ops if op["op"] == "roll"], Q(0))
    agree(plan["total_travel"], arb(travel), X.mid(), "the plan file's total_travel")
    said = plan["jaw_error_margin"]
    if (said is None) != (margin is None) or (said is not None and not arb(said) <= margin + Q(ROUNDING_REL) * X):
        raise Refuted(f"the plan file's jaw_error_margin: it says {said}, the checker derives "
                      f"{None if margin is None else num(margin)}")


def plan_figures(cert, h, ch):
    """Refuted unless plan.length, plan.paper_notation, replay.starts and the recorded cells are the plan's."""
    ops = cert["plan"]["operations"]
    notation = ", ".join("s" if op["op"] == "squeeze" else f"r_{op['x']:.2f}" for op in ops) or "(no operation)"
    starts = h.K if cert["plan"]["start"] == "edges" else 2 * h.K + cert["config"]["any_samples"]
    for key, said, true in (("plan.length", cert["plan"]["length"], len(ops)),
                            ("plan.paper_notation", cert["plan"]["paper_notation"], notation),
                            ("replay.starts", cert["replay"]["starts"], starts)):
        if said != true:
            raise Refuted(f"{key}: the certificate says {said!r}, the plan gives {true!r}")
    for i, e in enumerate(cert["evidence"]["operations"]):
        cell = ops[i].get("cell")
        if cell is None or not e["from"]:
            continue
        lo = max(f["cell"][0] for f in e["from"])  # the plan's cell: where no orientation's threshold falls
        hi = min(f["cell"][1] for f in e["from"])
        if not (abs(cell[0] - lo) <= ch.resolution_f and abs(cell[1] - hi) <= ch.resolution_f):
            raise Refuted(f"plan.operations[{i}].cell: the certificate says {cell}, the thresholds give [{lo}, {hi}]")


def resolution(h, g):
    """models/symmetry.py margin_resolution in balls: the larger of MARGIN_RESOLUTION_REL x X_rev and twice
    how far the states and maxima of d are from g-fold symmetric (F units)."""
    defect = arb(0)
    for F in ([h.F[k] for k in h.states], sorted((f for _, f in h.maxima), key=lambda a: a.mid())):
        q = len(F) // g
        for k in range(1, g):
            for j in range(q):
                defect = defect.max(abs(F[j + q * k] - F[j] - k * h.X_rev / g))
    return (Q(MARGIN_RESOLUTION_REL) * h.X_rev).max(2 * defect)


def friction_figures(cert, froms, loaded):
    """froms: (operation, what, the ``what`` its roll's need was first found under, its two-force need ball).
    Refuted unless rolls[] records one entry per roll and start orientation, in the evidence's order, with
    the derived need: per start within MU_RECORD_REL of the two-force need (or, under loads, at least the
    need found inside its phases), its closed form to CLOSED_FORM_REL, each roll's and the plan's the largest."""
    rolls, by_op = cert["rolls"], {}
    for i, what, first, need, state, theta in froms:
        by_op.setdefault(i, []).append((what, first, need, state, theta))
    if [r["operation"] for r in rolls] != sorted(by_op):
        raise Refuted(f"rolls: recorded for operations {[r['operation'] for r in rolls]}, the plan rolls at {sorted(by_op)}")
    ops, done = cert["plan"]["operations"], {}
    for r in rolls:
        entries, i = by_op[r["operation"]], r["operation"]
        if r["x"] != ops[i - 1]["x"] or len(r["per_state"]) != len(entries):
            raise Refuted(f"rolls[operation {i}]: the certificate records x = {r['x']} from {len(r['per_state'])} "
                          f"orientations; the plan rolls by {ops[i - 1]['x']} from {len(entries)}")
        key = (r["x"], tuple(id(need) for _, _, need, _, _ in entries))  # (a roll's needs are kept once per start and x)
        if done.get(key) == (r["per_state"], r["mu_required"]):
            continue
        done[key] = (r["per_state"], r["mu_required"])
        for e, (what, first, need, state, theta) in zip(r["per_state"], entries):
            if e["state"] != state:
                raise Refuted(f"rolls[operation {i}].per_state ({what}).state: the certificate says {e['state']!r}")
            agree(e["theta"], theta, 1, f"rolls[operation {i}].per_state ({what}).theta")
            true = loaded[first] if loaded is not None else need
            said = e["mu_required"]
            if true is None:  # under loads a contact lets go: no mu holds the part
                if said is not None or e["achievable"]:
                    raise Refuted(f"rolls[operation {i}].per_state ({what}): a contact lets go under the loads; the "
                                  f"certificate records mu_required {said}")
                continue
            if said is None or not e["achievable"]:
                raise Refuted(f"rolls[operation {i}].per_state ({what}): recorded as not achievable; it needs {num(true)}")
            low = true * (1 - MU_RECORD_REL)
            if not arb(said) >= low or (loaded is None and not arb(said) <= true * (1 + MU_RECORD_REL)):
                raise Refuted(f"rolls[operation {i}].per_state ({what}).mu_required: the certificate says {said}, "
                              f"the checker derives {num(true)}")
            cf = e.get("mu_closed_form")
            if (cf is None) != (loaded is not None) or (cf is not None and not abs(arb(cf) - need) <= CLOSED_FORM_REL * need):
                raise Refuted(f"rolls[operation {i}].per_state ({what}).mu_closed_form: the certificate says {cf}, "
                              f"the checker derives {num(need) if loaded is None else None}")
        top = _largest(e["mu_required"] for e in r["per_state"])
        if r["mu_required"] != top:
            raise Refuted(f"rolls[operation {i}].mu_required: the certificate says {r['mu_required']}, its starts need {top}")
    top = _largest(r["mu_required"] for r in rolls)
    if cert["mu_required"] != top:
        raise Refuted(f"mu_required: the certificate says {cert['mu_required']}, its rolls need {top}")


def _largest(needs):
    """The largest of recorded needs, None (no mu holds) when one is None, 0 without any (as certify records it)."""
    needs = list(needs)
    return None if None in needs else max(needs, default=0.0)


def outline_figures(cert, outline):
    """Refuted unless evidence.loads.outline (per ring, vertex indices with the material to the left)
    traces the outline the checker derived from part.vertices and part.rings (``outline``: exact
    (area, centroid))."""
    P = [(Q(x), Q(y)) for x, y in cert["part"]["vertices"]]
    rings = cert["evidence"]["loads"]["outline"]
    if any(i >= len(P) for ring in rings for i in ring):
        raise Refuted("evidence.loads.outline: a vertex index past the part's vertices")
    area, first = Q(0), [Q(0), Q(0)]
    for twice, moments in (ring_sums([P[i] for i in ring]) for ring in rings):
        area, first = area + twice / 2, [first[k] + moments[k] for k in (0, 1)]
    want, com = outline
    size = max(abs(v) for p in P for v in p) or Q(1)
    if not (abs(area - want) <= Q(AGREE_REL) * size * size and area > 0 and all(
            abs(first[k] / (6 * area) - com[k]) <= Q(AGREE_REL) * size for k in (0, 1))):
        raise Refuted(f"evidence.loads.outline: its area {float(area):.9g} and centroid are not the outline's "
                      f"({float(want):.9g}, from part.vertices and part.rings by the even-odd rule)")


def unit_figures(cert, h, outline):
    """Refuted unless every recorded metres-per-unit is the part's unit's, and the physical inertia at speed
    is the uniform prism of the hull from the loads (mass, centre of mass)."""
    u = METRES_PER_UNIT[cert["part"]["units"]]
    said = {"evidence.loads.length_unit_m": cert["evidence"]["loads"]["length_unit_m"]}
    if cert["dynamic"] is not None:
        said.update({f"dynamic.inertia.{k}.length_unit_m": cert["dynamic"]["inertia"][k]["length_unit_m"]
                     for k in ("physical", "simulated")})
    for key, value in said.items():
        if value != u:
            raise Refuted(f"{key}: the certificate says {value}, the part's unit {cert['part']['units']} is {u} m")
    if cert["dynamic"] is None:
        return
    phys, loads, V = cert["dynamic"]["inertia"]["physical"], cert["evidence"]["loads"], h.V
    area, com = outline
    mass = arb(Q(loads["density_kg_m3"])) * arb(Q(loads["thickness"])) * arb(area) * arb(Q(u)) ** 3
    if not abs(arb(phys["mass_kg"]) - mass) <= CLOSED_FORM_REL * mass:
        raise Refuted(f"dynamic.inertia.physical.mass_kg: the certificate says {phys['mass_kg']}, the outline and "
                      f"loads give {num(mass)}")
    size = max(abs(v[c]) for v in V for c in (0, 1))
    for c in (0, 1):
        if not abs(arb(phys["com_P"][c]) - arb(com[c])) <= arb(Q(AGREE_REL)) * arb(size):
            raise Refuted(f"dynamic.inertia.physical.com_P: the certificate says {phys['com_P']}, the "
                          f"outline's centroid is [{num(com[0])}, {num(com[1])}]")
