"""The verdict of a part report (reports/report.py) in words: the one the page's top and the
command line show.  A report is CERTIFIED only when the jaws' friction was judged and every
judged claim of the certificate holds; without a jaws' mu it says what was proven and what the
plan needs.
"""
from squeezeroll.models.numbers import fmt
from squeezeroll.models.wells import shallow_well_warning
from squeezeroll.verify.certificate import verdict_status as certificate_status

#: Dry silicon on silicon rarely has a friction coefficient above about this (the demo's jaws: 0.6).
MU_SILICON = 1.0
#: How the headline names each of the certificate's verdicts.
VERDICT_NAMES = {"orients": "orients", "records": "records", "friction": "friction",
                 "margin": "jaw-error margin", "vertex_tolerance": "vertex tolerance"}


def verdict_status(cert):
    """The report's verdict of certificate data ``cert`` (verify/certificate.verdict_status)."""
    return certificate_status(cert["certified"], cert["verdicts"]["friction"]["judged"])


def headline(data):
    """The report's headline, one clause a line: the verdict with what is proven and what fails,
    the friction the plan needs against the jaws', the least-friction plan when it needs less,
    how (and at which mu) the plan was simulated or that it was not, a shallow well, marginal
    states."""
    cert, f, cfg, u = data["certificate"], data["friction"], data["config"], data["part"]["units"]
    status = data["verdict"]["status"]
    proven = [VERDICT_NAMES[k] for k, v in cert["verdicts"].items() if v["judged"] and v["holds"]]
    failed = [VERDICT_NAMES[k] for k, v in cert["verdicts"].items() if v["judged"] and not v["holds"]]
    need = f["mu_required"]
    mu = cfg["mu_available"]
    words = [", ".join(proven) + " proven" if proven else "nothing proven"]
    if failed:
        words.append("FAILS: " + ", ".join(failed))
    if need is None:
        words.append("a roll cannot be held by friction at all")
    elif need > 0:
        words.append(f"needs mu >= {fmt(need, 4)}"
                     + (f" (implausible above about {fmt(MU_SILICON)} for silicon on silicon)"
                        if round(need, 3) > MU_SILICON else "")
                     + (f", the jaws have {fmt(mu, 4)}" if mu is not None else ""))
    else:
        words.append("needs no friction (no roll)")
    if mu is None:
        words.append("friction not judged (give --mu)")
    lines = [f"{status.upper()}: " + "; ".join(words)]
    lf = f["least_friction_plan"]
    if need is not None and f["mu_min"] is not None and f["mu_min"] < need * (1 - 1e-6):
        lines.append(f"the least-friction plan {lf['paper_notation']} (length {lf['length']}, {lf['file']}) needs only "
                     f"mu >= {fmt(f['mu_min'], 4)}")
    lines.append(simulation_words(data))
    shallow = shallow_well_warning(cert["wells"], u)
    if shallow:
        lines.append(shallow)
    lines += [f"marginal state [{m['edge']}, {m['jaw']}]: {m['why']}"
              for m in data["tolerance"].get("marginal_states", ())]
    return lines


def simulation_words(data):
    """One line: at which mu (and why that one) the plan was simulated and what came of it, or
    that it was not simulated."""
    sim, cfg = data["simulation"], data["config"]
    if sim is None:
        return ("nothing to simulate: the plan has no operation" if not data["plan"]["length"] else
                "not simulated (give --simulate): only the quasi-static model above speaks for it")
    if sim.get("error"):
        return f"simulation FAILED: {sim['error']}"
    result = sim.get("result") or {}
    mu = result.get("mu")
    if mu is None:
        at = "at the simulator's own mu"
    elif result.get("mu_source") == "given":
        at = f"at the jaws' mu = {fmt(mu, 4)}"
    else:
        at = f"at mu = {fmt(mu, 4)}, {result.get('mu_source', 'the simulator default')} (no --mu given)"
    outcome = {True: "every start ends where the plan says", False: "NOT every start ends where the plan says",
               None: "no verdict returned"}[sim["ok"]]
    return f"simulated in Drake from {len(sim['per_start'])} starts {at}: {outcome}"


def margin_words(margin, units):
    """The jaw-error margin in words (a plan without rolls has none)."""
    return "no roll, so no jaw-error margin" if margin is None else f"jaw-error margin {fmt(margin)} {units}"
