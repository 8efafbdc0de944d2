"""Commands of the verification stage: ``certify``, ``check``, ``friction``, ``model``."""
import json
from pathlib import Path

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.wells import shallow_well_warning
from squeezeroll.models.numbers import fmt
from squeezeroll.tools.common import (EXIT_BAD_INPUT, EXIT_NEGATIVE, EXIT_OK, MAX_MU, check_against_part,
                                      friction_options, int_at_least, load_arguments, members_argument, mu_argument,
                                      number_in, part_arguments, part_file_arguments, positive_float, read_part,
                                      start_argument, tolerance_class_arguments)

from squeezeroll.verify.certificate import verdict_status
from squeezeroll.verify.part_friction import MU_PLAUSIBLE


def cmd_certify(args):
    from squeezeroll.models.files import write_json
    from squeezeroll.planner.plan_file import read_plan
    from squeezeroll.verify.certify import CertifyConfig, certify

    plan, mech = read_plan(args.plan)
    check_against_part(args, mech, plan.part.units)
    expected = read_part(args)
    config = CertifyConfig(mu_available=args.mu, margin_required=args.margin,
                           friction=friction_options(args, plan.part.units),
                           vertex_tolerance=args.vertex_tolerance, etch_bias=args.etch_bias,
                           jaw_tilt_rad=args.jaw_tilt, jaw_error=args.jaw_error, tolerance_samples=args.members,
                           breaking_search=args.breaking_part is not None, tolerance_curves=args.curves)
    dynamic = None
    if args.trajectory:
        from squeezeroll.trajectories.dynamic_need import dynamic_need
        from squeezeroll.trajectories.traj_file import read_trajectory
        dynamic = dynamic_need(read_trajectory(args.trajectory, plan, mech))
    cert = certify(plan, mech, config, plan_path=args.plan, expected_part=expected, dynamic=dynamic)
    data = cert.to_dict()
    if args.output:
        write_json(args.output, data)
    if args.breaking_part:
        _write_breaking_part(args.breaking_part, plan, cert)
    if args.json:
        print(json.dumps(data, indent=2))
    else:
        _print_certificate(args, plan, cert)
    return EXIT_OK if cert.certified else EXIT_NEGATIVE


#: How the text output names each verdict, and what was not asked for.
VERDICT_WORDS = {
    "orients": ("orients the part", None),
    "records": ("the plan's records are true", None),
    "friction": ("no roll slips at mu = {mu}", "friction not judged (give --mu)"),
    "margin": ("jaw-error margin >= {margin} {u}", "required margin not judged (give --margin)"),
    "vertex_tolerance": ("proven for the class ({cls}): every member ends within {pose} rad of the nominal final "
                         "pose", "tolerance class not judged (give --vertex-tolerance, --etch-bias or --jaw-tilt)"),
}


def _print_certificate(args, plan, cert):
    u = plan.part.units
    print(f"plan {args.plan}: {plan.paper_notation()} (start {plan.start})")
    print(f"replayed from {cert.starts} starts: final set {list(cert.final_states)} "
          f"(goal: one class of the {cert.mechanical_symmetry_order}-fold mechanical symmetry)")
    if cert.rolls:
        print("roll  operation  x [" + u + "]   from            mu needed (Drake)  closed form")
    for k, r in enumerate(cert.rolls, start=1):
        for e in r.per_state:
            lab = f"state {e.state}" if isinstance(e.state, int) else e.state
            print(f"{k:4d}  {r.operation:9d}  {fmt(r.x, 4):>9}   {lab:<15s} {fmt(e.mu_required):>17s}  "
                  f"{fmt(e.mu_closed_form):>11s}")
    if cert.dynamic:
        d = cert.dynamic
        for r in d["rolls"]:
            print(f"  at speed: roll at operation {r['operation']} (peak {fmt(r['peak_speed'], 3)} {u}/s) needs "
                  f"{fmt(r['mu_physical'])} (the part's own inertia), {fmt(r['mu_simulated'])} (as simulated)")
        print(f"at the trajectory's speeds the plan needs mu = {fmt(cert.mu_required_dynamic)} "
              f"(+{100 * (cert.mu_required_dynamic / max(cert.mu_required, 1e-300) - 1):.2f} %; edge landings)")
    print(f"plan needs mu = {fmt(cert.mu_required)}; jaw-error margin {fmt(cert.jaw_error_margin)} {u} "
          f"(resolution {fmt(cert.margin_resolution, 3)} {u})")
    w = cert.wells
    print(f"shallowest well relied on: state {w['state']} {w['label']}, depth {fmt(w['shallowest_depth'], 4)} {u} "
          f"({fmt(100 * w['relative_to_diameter'], 3)} % of the diameter)"
          + (f"; wells under {fmt(w['min_well_depth'])} {u} planned as unreliable" if w["min_well_depth"] else ""))
    shallow = shallow_well_warning(w, u)
    if shallow:
        print(f"WARNING: {shallow}")
    if cert.tolerance:
        _print_tolerance(cert.tolerance, u)
    t = cert.tolerance or {}
    words = {"mu": fmt(args.mu), "margin": fmt(args.margin), "u": u,
             "cls": _class_words(t.get("checked"), u), "pose": fmt((t.get("checked") or {}).get("pose_within_rad"), 3)}
    for name, v in cert.verdicts.items():
        judged, unjudged = VERDICT_WORDS[name]
        if v.judged:
            print(f"  [{'ok' if v.holds else 'FAILS'}] {judged.format(**words)}")
            for reason in v.reasons:
                print(f"      - {reason}")
        else:
            print(f"  [--] {unjudged}")
    if not args.trajectory and plan.operations:
        print("not simulated: squeezeroll simulate PLAN.json runs the plan in Drake from every start")
    print(verdict_line(cert))
    if args.output:
        print(f"wrote {args.output}")


def verdict_line(cert):
    """The certificate's verdict in one line: what is proven, what FAILS, what was not judged."""
    failed = [name for name, v in cert.verdicts.items() if v.judged and not v.holds]
    return (verdict_status(cert.certified, cert.friction.judged).upper()
            + f": {', '.join(cert.certified_for) or 'nothing'} proven"
            + (f"; FAILS: {', '.join(failed)}" if failed else "")
            + (f"; not judged: {', '.join(cert.not_judged)}" if cert.not_judged else ""))


def _class_words(checked, u):
    """The judged class in words (from the certificate's tolerance.checked)."""
    from squeezeroll.models.pose_bands import ToleranceClass
    from squeezeroll.planner.class_plan import describe_class

    if not checked:
        return ""
    tol = ToleranceClass(**{k: checked[k] for k in ToleranceClass().to_dict()})
    return describe_class(tol, u) + ("; the class the plan was planned for" if checked["class_from"].startswith("the plan")
                                     else "")


def _print_tolerance(t, u):
    """The guaranteed tolerances (proofs), what holds each open, and the breaking members found."""
    pose = t["pose_within_rad"]
    print(f"guaranteed vertex tolerance {fmt(t['vertex_tolerance_guaranteed'], 4)} {u} at jaw error "
          f"{fmt(t['jaw_error'])} {u} (proof): every such part ends within "
          + (f"{fmt(pose, 3)} rad of the nominal final pose" if pose is not None else "- (none is proven)"))
    print(f"  held open by: {t['weakest_event']['text']}")
    for m in t["marginal_states"]:
        print(f"  marginal: [{m['edge']}, {m['jaw']}]: {m['why']}")
    b = t["breaking_part"]
    print("  smallest breaking vertex error found: "
          + (f"{fmt(b['vertex_error'], 4)} {u} (ends {fmt(b['pose_error_rad'], 3)} rad off; guaranteed / found = "
             f"{t['guaranteed_over_breaking']:.3f})" if b else "none found" if t["breaking_searched"] else
             "not searched (give --breaking-part FILE or a class to judge)"))
    for key, name, unit in (("etch_bias", "etch bias", u), ("jaw_tilt", "jaw tilt", "rad")):
        s = t[key]
        found = s.get("breaking")
        print(f"guaranteed {name} {fmt(s['guaranteed'], 4)} {unit}"
              + (f" (every member within {fmt(s['pose_within_rad'], 3)} rad"
                 + (f"; proven in {len(s['cells'])} cells along the bias)" if s.get("cells") else ")")
                 if s["pose_within_rad"] is not None else "")
              + (f"; smallest breaking {name} found {fmt(found['value'], 4)} {unit} (guaranteed / found = "
                 f"{s['guaranteed_over_breaking']:.3f})" if found else ""))
    if "sampled" in t:
        sm = t["sampled"]
        print(f"sampled: {sm['samples'] - sm['failures']} of {sm['samples']} members of the class end in the nominal "
              f"final pose (evidence; the farthest {fmt(sm['worst_pose_error_rad'], 3)} rad from it)")


def _write_breaking_part(path, plan, cert):
    """Write the adversarial search's breaking part as a part file (or say there is none)."""
    from squeezeroll.models.files import write_json
    from squeezeroll.verify.tolerance import breaking_part_file

    b = (cert.tolerance or {}).get("breaking_part")
    if b is None:
        raise SqueezeRollError(f"{path}: not written; the search found no part that breaks the plan.")
    write_json(path, breaking_part_file(plan.part, b))


def cmd_check(args):
    from squeezeroll.models.files import read_json
    from squeezeroll.verify.checker import check

    status, lines = check(read_json(args.certificate, what="certificate"), folder=Path(args.certificate).parent)
    if status == EXIT_BAD_INPUT:
        raise SqueezeRollError(f"{args.certificate}: {lines[0]}")
    print("\n".join(lines))
    return status


def cmd_friction(args):
    from squeezeroll.models.mechanics import Mechanics
    from squeezeroll.planner.plan_file import plan_to_dict, write_plan
    from squeezeroll.verify.part_friction import part_friction

    part = read_part(args)
    mech = Mechanics(part.hull)
    check_against_part(args, mech, part.units)
    if args.curve:
        if args.margin is not None:
            raise SqueezeRollError("--curve covers every margin; give it without --margin.")
        return _friction_curve(args, part, mech)
    pf = part_friction(part, mech, start=args.start, stroke=args.stroke, margin=args.margin)
    plausible = pf.mu_min <= args.mu_limit
    if args.output:
        write_plan(pf.plan, args.output, mech)
    out = {"part": part.name, "units": part.units, "start": args.start, "margin": pf.margin,
           "mu_min": pf.mu_min, "mu_min_shortest": pf.mu_min_shortest,
           "plausible": plausible, "mu_limit": args.mu_limit,
           "plan": plan_to_dict(pf.plan, mech), "shortest_plan": plan_to_dict(pf.shortest_plan, mech)}
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        u = part.units
        print(f"part {part.name!r} ({u}), start {args.start}, jaw-error margin >= {fmt(pf.margin)} {u}")
        print(f"minimum friction coefficient: {fmt(pf.mu_min)}"
              + f" with {pf.plan.paper_notation()} (length {pf.plan.length})")
        print(f"among shortest plans: {fmt(pf.mu_min_shortest)} with {pf.shortest_plan.paper_notation()} "
              f"(length {pf.shortest_plan.length})")
        if not plausible:
            print(f"IMPLAUSIBLE: the part needs mu = {fmt(pf.mu_min, 3)} > {fmt(args.mu_limit)}; "
                  "do not fabricate a gripper for this plan")
        if args.output:
            print(f"wrote {args.output}")
    return EXIT_OK if plausible else EXIT_NEGATIVE


def _friction_curve(args, part, mech):
    from squeezeroll.models.files import write_atomic
    from squeezeroll.verify.friction_curve import friction_curve

    curve = friction_curve(part, mech, start=args.start, stroke=args.stroke)
    if args.output:
        write_atomic(args.output, curve.to_csv())
    if args.json:
        print(json.dumps({"part": part.name, "units": part.units, "start": args.start, **curve.to_dict()}, indent=2))
        return EXIT_OK
    u = part.units
    print(f"part {part.name!r} ({u}), start {args.start}: least friction against the required jaw-error margin, "
          f"from {fmt(curve.resolution, 3)} to {fmt(curve.largest_margin)} {u} ({len(curve.steps)} steps)")
    print(f"{'margin up to [' + u + ']':>20s}  {'% X_rev':>9s}  {'mu_min':>17s}  {'mu_min_shortest':>17s}  length  plan")
    for step in curve.steps:
        print(f"{fmt(step.margin):>20}  {fmt(100 * step.margin / mech.X_rev, 4):>9}  {_range(step.mu_min_lo, step.mu_min):>17s}  "
              f"{_range(step.mu_min_shortest_lo, step.mu_min_shortest):>17s}  {step.length:6d}  "
              f"{step.plan.paper_notation()}")
    print("a step applies to required margins from the next step's margin (excluded) up to its own; "
          "a range a..b rises from a to b over the step")
    if args.output:
        print(f"wrote {args.output}")
    return EXIT_OK


def _range(lo, hi):
    return fmt(hi) if abs(hi - lo) <= 1e-12 * abs(hi) else f"{fmt(lo)}..{fmt(hi)}"


def cmd_model(args):
    from squeezeroll.models.drake.prism import write_part_model
    from squeezeroll.models.drake.scene import write_gripper_sdf

    part = read_part(args)
    if args.jaws_at is not None and not args.gds:
        raise SqueezeRollError("--jaws-at draws the jaws into the GDS cell; give it with --gds.")
    gds = _write_gds(part, args) if args.gds else None
    paths = write_part_model(part, args.output, length_unit=args.length_unit)
    gripper = f"{args.output}/gripper.sdf"
    write_gripper_sdf(gripper)
    if args.json:
        print(json.dumps({"sdf": str(paths.sdf), "obj": str(paths.obj), "gripper": gripper,
                          "length_unit": args.length_unit, "gds": None if gds is None else str(gds)}, indent=2))
    else:
        print(f"wrote {paths.sdf}, {paths.obj} (lengths in {args.length_unit}) and {gripper}"
              + (f", and the GDS cell {gds} (in {part.units})" if gds else ""))
    return EXIT_OK


def _write_gds(part, args):
    """The part as a GDS cell in DIR/<name>.gds, with the jaws at state --jaws-at when asked."""
    from squeezeroll.models.formats.gds_write import write_gds
    from squeezeroll.models.mechanics import Mechanics

    jaws = None
    if args.jaws_at is not None:
        mech = Mechanics(part.hull)
        if args.jaws_at >= mech.num_states:
            raise SqueezeRollError(f"--jaws-at must be a state id from 0 to {mech.num_states - 1}; given {args.jaws_at}.")
        jaws = (float(mech.state_theta[args.jaws_at]), mech)
    return write_gds(part, f"{args.output}/{part.name}.gds", jaws=jaws)


def register(sub):
    q = sub.add_parser("certify", help="certify a plan: replay, friction per roll and state, margin, tolerance",
                       epilog="Example: squeezeroll certify plan.json --mu 0.6 --margin 0.01 --vertex-tolerance 0.05 -o cert.json")
    q.add_argument("plan", help="plan file")
    mu_argument(q)
    q.add_argument("--margin", type=positive_float("--margin", "part units"), metavar="D",
                   help="jaw-error margin the gripper needs, part units (the plan's must be at least D)")
    part_file_arguments(q, flag="--part", help="the part file the plan must be for (default: the part stored in the "
                                               "plan)")
    load_arguments(q)
    tolerance_class_arguments(q, "prove the plan for")
    members_argument(q)
    q.add_argument("--curves", action="store_true",
                   help="also give the trade-off curves D(e) (jaw error) and D(G) (jaw tilt)")
    q.add_argument("--breaking-part", metavar="FILE",
                   help="search for the smallest vertex error, bias and tilt that break the plan and write the "
                        "breaking vertex part here")
    q.add_argument("--trajectory", metavar="TRAJ",
                   help="the plan's trajectory ('squeezeroll trajectory -o TRAJ'): also judge the friction its rolls "
                        "need at their speeds (edge landings)")
    q.add_argument("-o", "--output", help="write the certificate JSON here")
    q.add_argument("--json", action="store_true", help="machine-readable output")
    q.set_defaults(func=cmd_certify)

    q = sub.add_parser("check", help="re-verify a certificate independently, in rigorous arithmetic",
                       epilog="Example: squeezeroll certify plan.json --mu 0.6 -o cert.json && squeezeroll check cert.json")
    q.add_argument("certificate", help="certificate JSON written by 'squeezeroll certify -o'")
    q.set_defaults(func=cmd_check)

    q = sub.add_parser("friction", help="a part's minimum friction coefficient and the plan that attains it",
                       epilog="Example: squeezeroll friction models/parts/pentagon_fig6.json --margin 0.1; "
                              "squeezeroll friction models/parts/pentagon_fig6.json --curve -o curve.csv")
    part_arguments(q)
    start_argument(q)
    q.add_argument("--margin", type=positive_float("--margin", "part units"),
                   help="required jaw-error margin, part units (default 1e-3 x X_rev)")
    q.add_argument("--curve", action="store_true",
                   help="the least friction at every required margin, from the resolution to the largest margin "
                        "any plan has (with -o: a CSV)")
    q.add_argument("--mu-limit", type=number_in("--mu-limit", 0.0, MAX_MU), default=MU_PLAUSIBLE,
                   help="coefficients above this are reported as implausible (exit 1)")
    q.add_argument("-o", "--output", help="write the least-friction plan here (with --curve: the curve as CSV)")
    q.set_defaults(func=cmd_friction)

    q = sub.add_parser("model", help="write the part's Drake SDF + OBJ mesh and the gripper SDF",
                       epilog="Example: squeezeroll model models/parts/rectangle.json -o out/rectangle_model")
    part_file_arguments(q)
    q.add_argument("--length-unit", default="m", help="length unit of the written files (default m, SDF's)")
    q.add_argument("--gds", action="store_true", help="also write the part as a GDS cell (in its own units)")
    q.add_argument("--jaws-at", type=int_at_least("--jaws-at", 0), metavar="STATE",
                   help="with --gds: draw the part turned to state STATE between the two jaws (layers 2-4)")
    q.add_argument("-o", "--output", required=True, help="output folder")
    q.add_argument("--json", action="store_true", help="machine-readable output")
    q.set_defaults(func=cmd_model)
