"""Commands of the trajectories stage: ``trajectory`` (jaw motion files) and ``simulate`` (Drake)."""
import json
import math

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.numbers import fmt
from squeezeroll.tools.common import (EXIT_NEGATIVE, EXIT_OK, fabricated_argument, mu_argument, number_in,
                                      positive_float, positive_int, preload_argument, scheduler_address, seed_argument,
                                      tolerance_class_arguments, workers_argument)

#: How far each motion limit may lie from its default (a factor either way): beyond it a plan's
#: motion takes days or a blink, and its profiles lose precision.
LIMIT_FACTOR = 1e4
#: The most samples a trajectory file holds (its duration x --rate).
MAX_SAMPLES = 500_000
#: The longest trajectory simulate runs, s (a longer one comes from limits far below the defaults).
MAX_SIMULATED_S = 3600.0
#: The most starts or grippers of a gang simulate takes on.
MAX_SIMULATIONS = 10_000


def trajectory_config(args, part):
    """TrajectoryConfig from the limit, grasp and landing options (part units, uN); each limit is
    checked against its default for ``part`` first (within LIMIT_FACTOR either way)."""
    from squeezeroll.trajectories.config import TrajectoryConfig, TrajectoryLimits
    defaults = TrajectoryLimits().resolve(part)
    for name, default, unit in zip(("vmax", "amax", "jmax"), defaults, ("/s", "/s^2", "/s^3")):
        value = getattr(args, name)
        if value is not None and not default / LIMIT_FACTOR <= value <= default * LIMIT_FACTOR:
            raise SqueezeRollError(f"--{name} must be from {fmt(default / LIMIT_FACTOR, 3)} to "
                                   f"{fmt(default * LIMIT_FACTOR, 3)} {part.units}{unit} for this part ({fmt(LIMIT_FACTOR)} "
                                   f"times below or above its default {fmt(default, 3)}); given {fmt(value)}.")
    limits = TrajectoryLimits(vmax=args.vmax, amax=args.amax, jmax=args.jmax, profile=args.profile)
    return TrajectoryConfig(limits=limits, preload_N=args.preload * 1e-6,
                            landing_allowance=None if args.no_landing_stops else args.dynamic_allowance)


def limit_arguments(q):
    q.add_argument("--vmax", type=positive_float("--vmax", "part units/s"),
                   help="speed limit, part units/s (default 0.25 diagonal/s; within 1e4 times below or above it)")
    q.add_argument("--amax", type=positive_float("--amax", "part units/s^2"),
                   help="acceleration limit, part units/s^2 (default 2 diag/s^2; within 1e4 times below or above it)")
    q.add_argument("--jmax", type=positive_float("--jmax", "part units/s^3"),
                   help="jerk limit, part units/s^3 (default 20 diag/s^3; within 1e4 times below or above it)")
    q.add_argument("--profile", choices=("scurve", "minjerk"), default="scurve",
                   help="scurve: time-optimal under the limits (default); minjerk: minimum-jerk quintic")
    preload_argument(q)
    stops = q.add_mutually_exclusive_group()
    stops.add_argument("--dynamic-allowance", type=number_in("--dynamic-allowance", 0.0, 1e6, low_open=False),
                       metavar="F", default=0.0,
                       help="each roll comes to rest where an edge landing on the upper jaw would need "
                            "more than (1 + F) x the plan's quasi-static need (default 0)")
    stops.add_argument("--no-landing-stops", action="store_true",
                       help="the rolls never stop: their landings' impulses raise the need at speed")


def cmd_trajectory(args):
    from squeezeroll.planner.plan_file import read_plan
    from squeezeroll.trajectories.jaw_trajectory import build_trajectory
    from squeezeroll.trajectories.traj_file import write_trajectory

    from dataclasses import replace
    from squeezeroll.trajectories.dynamic_need import dynamic_need

    plan, mech = read_plan(args.plan)
    config = trajectory_config(args, plan.part)
    traj = build_trajectory(plan, mech, config)
    if traj.duration * args.rate > MAX_SAMPLES:
        raise SqueezeRollError(f"--rate x the trajectory's duration must be at most {MAX_SAMPLES} samples; given "
                               f"{fmt(args.rate)} Hz x {fmt(traj.duration, 4)} s (lower --rate, or raise --vmax, --amax, "
                               f"--jmax).")
    unstopped = traj if config.landing_allowance is None else build_trajectory(
        plan, mech, replace(config, landing_allowance=None))
    need, need_unstopped = dynamic_need(traj), dynamic_need(unstopped)
    stops = [len(ph.upper.profile.pieces) - 1 for ph in traj.phases if ph.kind == "roll"]
    theta0 = float(traj.starts[0]) if args.theta0 is None else args.theta0
    check = traj.limit_check()
    csv_path, json_path = write_trajectory(traj, args.output, rate_hz=args.rate, theta0=theta0, plan_path=args.plan)
    if args.json:
        out = {"csv": str(csv_path), "json": str(json_path), "duration_s": traj.duration, "limit_check": check,
               "phases": [ph.to_dict() for ph in traj.phases]}
        out["landing_stops"] = {"allowance": config.landing_allowance, "stops_per_roll": stops,
                                "duration_without_stops_s": unstopped.duration,
                                "time_cost_s": traj.duration - unstopped.duration, "need": need.to_dict(),
                                "need_without_stops": need_unstopped.to_dict()}
        print(json.dumps(out, indent=2))
    else:
        u = plan.part.units
        r = traj.resolved
        print(f"plan {args.plan}: {plan.paper_notation()} (start {plan.start}); {len(traj.phases)} phases, "
              f"{traj.duration:.3f} s, {r.profile} profiles")
        for ph in traj.phases:
            print(f"  {ph.t0:8.3f} - {ph.t1:8.3f} s  {ph.kind:<8s} lower {ph.lower.mode:<9s} upper {ph.upper.mode:<9s} "
                  f"{ph.label}")
        print(f"limits: vmax {fmt(r.vmax, 4)} {u}/s, amax {fmt(r.amax, 4)} {u}/s^2, jmax {fmt(r.jmax, 4)} {u}/s^3; "
              f"grip {fmt(r.preload_N * 1e6, 4)} uN")
        for axis, a in check["axes"].items():
            print(f"  {axis} jaw peaks: v {fmt(a['peak_v'], 4)}, a {fmt(a['peak_a'], 4)}, j {fmt(a['peak_j'], 4)}: "
                  f"{'within the limits' if a['ok'] else 'LIMIT EXCEEDED'}")
        if config.landing_allowance is None:
            print(f"the rolls never stop: at speed they need mu = {fmt(need.mu_dynamic)} against "
                  f"{fmt(need.mu_static)} quasi-static")
        elif not any(stops):
            print(f"landing stops (allowance {fmt(config.landing_allowance)}): no edge lands too hard; at speed the "
                  f"rolls need mu = {fmt(need.mu_dynamic)} against {fmt(need.mu_static)} quasi-static")
        else:
            print(f"landing stops (allowance {fmt(config.landing_allowance)}): the rolls come to rest "
                  f"{', '.join(str(k) for k in stops)} time(s) where an edge would land too hard; at speed they need "
                  f"mu = {fmt(need.mu_dynamic)} against {fmt(need.mu_static)} quasi-static (without stops "
                  f"{fmt(need_unstopped.mu_dynamic)}); this costs {traj.duration - unstopped.duration:.3f} s")
        print(f"wrote {csv_path} and {json_path} ({fmt(args.rate)} Hz)")
    return EXIT_OK if check["ok"] else EXIT_NEGATIVE


CLASS_OPTIONS = ("vertex_tolerance", "etch_bias", "jaw_tilt")


def simulated_trajectory_config(args, plan, mech):
    """trajectory_config for a simulation, whose trajectory may last at most MAX_SIMULATED_S."""
    from squeezeroll.trajectories.jaw_trajectory import build_trajectory

    config = trajectory_config(args, plan.part)
    duration = build_trajectory(plan, mech, config).duration
    if duration > MAX_SIMULATED_S:
        raise SqueezeRollError(f"simulate runs trajectories of at most {fmt(MAX_SIMULATED_S)} s; the limits given make "
                               f"this one {fmt(duration, 4)} s (raise --vmax, --amax, --jmax).")
    return config


def cmd_simulate(args):
    from squeezeroll.planner.plan_file import read_plan
    from squeezeroll.trajectories.run_plan import simulate_plan
    from squeezeroll.trajectories.sim_config import SimulationConfig

    plan, mech = read_plan(args.plan)
    if args.gang is not None and args.starts != "all":
        raise SqueezeRollError("--gang and --starts exclude each other; give one.")
    if args.fabricated is not None or args.fabricated_part is not None:
        return cmd_simulate_fabricated(args, plan, mech)
    if any(getattr(args, name) is not None for name in CLASS_OPTIONS + ("seed",)):
        raise SqueezeRollError("--vertex-tolerance, --etch-bias, --jaw-tilt and --seed state the class the parts of "
                               "--fabricated N are drawn from; give --fabricated N.")
    sim = simulate_plan(plan, mech, mu=args.mu, starts=args.starts, gang=args.gang,
                        trajectory_config=simulated_trajectory_config(args, plan, mech),
                        sim_config=SimulationConfig(contact_model=args.contact_model), meshcat_html=args.meshcat_html,
                        workers=args.workers, scheduler=args.scheduler)
    if args.json:
        print(json.dumps(sim.to_dict(), indent=2, allow_nan=False))
        return EXIT_OK if sim.ok else EXIT_NEGATIVE
    rep = sim.report
    u = plan.part.units
    setup = rep.setup
    what = f"a gang of {len(rep.results)} grippers driven together" if rep.gang else f"{len(rep.results)} starts"
    print(f"plan {args.plan}: {plan.paper_notation()} (start {plan.start}); {what}; "
          f"mu = {fmt(sim.mu, 4)} ({sim.mu_source})")
    for note in sim.unresolved:
        print(f"note: {note}; a wrong final state there is beyond what the simulation decides")
    n = sim.need
    if n.mu_static > 0:
        print(f"friction need: {fmt(n.mu_static)} quasi-static; at the trajectory's speeds {fmt(n.mu_simulated)} with "
              f"the simulation's inertia, {fmt(n.mu_physical)} with the part's own (edge landings)")
    print(f"Drake: {setup.contact.contact_model} contact, SAP, dt = {fmt(setup.time_step * 1e3, 3)} ms, "
          f"trajectory {sim.trajectory.duration:.2f} s, mass x {fmt(setup.mass_scale, 3)} (quasi-static)")
    print(f"{'#':>3} {'theta0 deg':>10} {'plan':>5} {'sim':>4} {'final deg':>10} {'error deg':>10}  "
          f"{'slip burst lower/upper [' + u + ']':<28} {'mu used':>8} verdict")
    for k, r in enumerate(rep.results, start=1):
        roll_ops = [i for i, op in enumerate(plan.operations) if op.kind == "roll"]
        lo = max((r.op_burst[i][0] for i in roll_ops), default=0.0)
        up = max((r.op_burst[i][1] for i in roll_ops), default=0.0)
        used = max((max(r.op_friction[i]) for i in roll_ops), default=0.0)  # the most its rolls used
        print(f"{k:>3} {math.degrees(r.theta0):>10.3f} {r.predicted_state:>5d} {r.final_state:>4d} "
              f"{math.degrees(r.final_theta):>10.3f} {r.angle_error_deg:>10.4f}  {fmt(lo, 3) + ' / ' + fmt(up, 3):<28} "
              f"{fmt(used, 4):>8} {'OK' if r.ok else 'FAIL: ' + r.failure}")
    n_ok = sum(r.ok for r in rep.results)
    print(f"{n_ok} of {len(rep.results)} {'grippers' if rep.gang else 'starts'} end in the planned state without "
          f"slipping; {rep.wall_time_s:.2f} s wall on {rep.workers} process(es), {rep.sim_time_s:.1f} s simulated, "
          f"real-time factor {fmt(rep.real_time_factor, 3)}")
    if sim.html:
        print(f"wrote {sim.html}")
    print("OK" if sim.ok else "FAIL")
    return EXIT_OK if sim.ok else EXIT_NEGATIVE


def cmd_simulate_fabricated(args, plan, mech):
    """simulate --fabricated N (parts drawn from a class) or --fabricated-part FILE (one part)."""
    from squeezeroll.models.pose_bands import ToleranceClass
    from squeezeroll.planner.class_plan import describe_class
    from squeezeroll.trajectories.fabricated import FABRICATION_SEED, given_member, simulate_fabricated
    from squeezeroll.trajectories.sim_config import SimulationConfig

    given = [name for name in CLASS_OPTIONS if getattr(args, name) is not None]
    if args.gang is not None or args.starts != "all":
        raise SqueezeRollError("fabricated parts are simulated from every start, one gripper each; "
                               "--gang and --starts do not apply.")
    seed = FABRICATION_SEED if args.seed is None else args.seed
    if args.fabricated_part is not None:
        if args.fabricated is not None or given or args.seed is not None:
            raise SqueezeRollError("--fabricated-part FILE simulates that one part; --fabricated N and its class "
                                   "options exclude it.")
        from squeezeroll.models.formats.part_files import load_part
        tol, members, count = None, [given_member(plan, load_part(args.fabricated_part))], None
    else:
        if given:
            tol = ToleranceClass(vertex_error=args.vertex_tolerance or 0.0, etch_bias=args.etch_bias or 0.0,
                                 jaw_tilt_rad=args.jaw_tilt or 0.0)
        elif plan.tolerance_class is not None:  # the process the plan was planned for; its jaw error is not simulated
            tol = plan.tolerance_class.with_(jaw_error=0.0)
        else:
            raise SqueezeRollError("--fabricated N draws its parts from a tolerance class; give --vertex-tolerance, "
                                   "--etch-bias or --jaw-tilt (or plan for one: plan --vertex-tolerance).")
        members, count = None, args.fabricated
    fab = simulate_fabricated(plan, mech, tol=tol, count=count, members=members, seed=seed, mu=args.mu,
                              trajectory_config=simulated_trajectory_config(args, plan, mech),
                              sim_config=SimulationConfig(contact_model=args.contact_model),
                              workers=args.workers, scheduler=args.scheduler, meshcat_html=args.meshcat_html)
    ok = fab.oriented == len(fab.parts)
    if args.json:
        print(json.dumps({"plan": args.plan, "ok": ok, "fabricated": fab.to_dict()}, indent=2, allow_nan=False))
        return EXIT_OK if ok else EXIT_NEGATIVE
    u = plan.part.units
    what = (f"{len(fab.parts)} parts drawn from the class ({describe_class(tol, u)}"
            + ("" if given else ", the plan's") + f"; seed {seed}, every other on its boundary)"
            if tol else f"the part {args.fabricated_part}")
    print(f"plan {args.plan}: {plan.paper_notation()} (start {plan.start}); {what}; mu = {fmt(fab.mu, 4)} "
          f"({fab.mu_source})")
    for note in fab.unresolved:
        print(f"note: {note}; a part that ends elsewhere there is beyond what the simulation decides")
    print(f"{'#':>3} {'tilt rad':>9} {'boundary':>8} {'starts ok':>9} {'worst pose error rad':>21} {'limit rad':>9} "
          f"{'kinematics':>10}  verdict")
    for p in fab.parts:
        k = p.worst_start
        print(f"{p.index + 1:>3} {fmt(p.member.tilt_rad, 4):>9} {'yes' if p.member.on_boundary else 'no':>8} "
              f"{int((p.pose_error_rad < p.limit_rad).sum()):>4} / {len(p.results):<3} {fmt(p.pose_error_rad[k], 4):>21} "
              f"{fmt(p.limit_rad[k], 4):>9} {'orients' if p.predicted_oriented else 'breaks':>10}  "
              f"{'oriented' if p.oriented else 'NOT oriented: ' + (p.results[k].failure or 'out of the final pose')}")
    print(f"yield: {fab.oriented} of {len(fab.parts)} parts ({fmt(100 * fab.yield_fraction, 3)} %) end in the nominal final "
          f"pose from every start; {fab.wall_time_s:.1f} s wall ({fab.wall_time_s / len(fab.parts):.1f} s per part)")
    if fab.html:
        print(f"wrote {fab.html} (the worst part's worst start)")
    print("OK" if ok else "FAIL")
    return EXIT_OK if ok else EXIT_NEGATIVE


def starts_argument(text):
    if text == "all":
        return text
    return str(positive_int("--starts", MAX_SIMULATIONS)(text))


def register(sub):
    q = sub.add_parser("trajectory", help="smooth jaw trajectory of a plan (CSV + JSON for a controller)",
                       epilog="Example: squeezeroll trajectory plan.json --vmax 20 --rate 200 -o out/traj")
    q.add_argument("plan", help="plan file")
    limit_arguments(q)
    q.add_argument("--rate", type=number_in("--rate", 0.0, 1e5, "Hz"), default=100.0, metavar="HZ",
                   help=f"sample rate of the files, Hz (default 100; at most {MAX_SAMPLES} samples in all)")
    q.add_argument("--theta0", type=number_in("--theta0", -2 * math.pi, 2 * math.pi, "rad", low_open=False),
                   help="start orientation (rad, within one turn either way) of the planned columns (default: the "
                        "first start of the plan's convention)")
    q.add_argument("-o", "--output", required=True, metavar="TRAJ", help="writes TRAJ.csv and TRAJ.json")
    q.add_argument("--json", action="store_true", help="machine-readable output")
    q.set_defaults(func=cmd_trajectory)

    q = sub.add_parser("simulate", help="simulate a plan's trajectory in Drake from every start (or a gang)",
                       epilog="Example: squeezeroll simulate plan.json --starts all --meshcat-html sim.html")
    q.add_argument("plan", help="plan file")
    mu_argument(q, default_words="1.25 x the plan's closed-form need")
    q.add_argument("--starts", type=starts_argument, default="all",
                   help="'all' (default): every edge orientation for a plan of start edges, one start in every "
                        "state's basin for start any; or a count N: N of the edge orientations (start edges) or N "
                        f"seeded random orientations (start any), at most {MAX_SIMULATIONS}")
    q.add_argument("--gang", type=positive_int("--gang", MAX_SIMULATIONS), metavar="N",
                   help="simulate N grippers together, driven by the same trajectory, random starts")
    q.add_argument("--meshcat-html", metavar="FILE", help="write the recorded simulation as one offline HTML page")
    q.add_argument("--contact-model", choices=("point", "hydroelastic_with_fallback"), default="point",
                   help="Drake contact model (default point; see reports/simulation_agreement.md)")
    workers_argument(q, "simulating the starts")
    q.add_argument("--scheduler", type=scheduler_address,
                   help="simulate each start as a task on a Dask distributed cluster at this address "
                        "(tcp://host:8786; not with --gang)")
    fabricated_argument(q, "and print the yield")
    tolerance_class_arguments(q, "the class of --fabricated (default: the plan's, if any):", jaw_error=False)
    seed_argument(q, None, "the fabricated parts", default_words="0")
    q.add_argument("--fabricated-part", metavar="FILE",
                   help="simulate this fabricated part (a part file in the plan's units and vertex count, e.g. "
                        "certify --breaking-part's) with the plan's motion, from every start")
    limit_arguments(q)
    q.add_argument("--json", action="store_true", help="machine-readable output")
    q.set_defaults(func=cmd_simulate)
