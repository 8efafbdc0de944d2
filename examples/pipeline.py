# %% [markdown]
# # squeezeroll: the pipeline on one part
#
# A walk through the stages on the paper's Fig. 6 pentagon (a 5-gon in micrometres): its
# mechanics, the shortest sensorless plan, the certificate with the friction each roll needs,
# the friction at the trajectory's speeds, a Drake simulation of one start and its meshcat
# replay.  A percent-format script: run it with `python examples/pipeline.py`, or open it as a
# notebook with jupytext (`jupytext --to notebook examples/pipeline.py`).  Figures and the
# replay go to the folder in `SQUEEZEROLL_EXAMPLE_OUT` (default `example-out`).
#
# `tests/test_example.py` runs this file.

# %%
import os
from pathlib import Path

from squeezeroll.models import Mechanics, bundled_part
from squeezeroll.planner import make_plan
from squeezeroll.reports import plot_friction, plot_functions, plot_part, plot_plan
from squeezeroll.trajectories import TrajectoryConfig, build_trajectory, dynamic_need, simulate_plan
from squeezeroll.verify import CertifyConfig, certify

out = Path(os.environ.get("SQUEEZEROLL_EXAMPLE_OUT", "example-out"))
out.mkdir(parents=True, exist_ok=True)

# %% [markdown]
# ## The part and its mechanics
# The jaw distance d(theta), its states (the stable edge orientations) and the thresholds of
# each roll: `models/__init__.py` lists the paper's notation beside ours.

# %%
part = bundled_part("pentagon_fig6")   # models/parts/pentagon_fig6.json; load_part(path) reads yours
mech = Mechanics(part.hull)
print(f"{part.name}: {len(part.hull)} hull vertices, {mech.num_states} states, X_rev = {mech.X_rev:.4g} {part.units}")
plot_part(part, out / "part.png")
plot_functions(part, mech, out / "functions.png")

# %% [markdown]
# ## The shortest plan, and its certificate
# The planner searches over sets of states; the certificate replays the plan from every start
# and bounds the friction of every roll from every state before it (Drake contact-wrench
# program), and proves a fabrication tolerance.

# %%
plan = make_plan(part, mech=mech)
cert = certify(plan, mech, CertifyConfig(mu_available=0.6))
print(plan.paper_notation(), "- final states", plan.final_states, "- certified for mu = 0.6:", cert.certified)
print(f"needs mu = {cert.mu_required:.4f}; guaranteed vertex tolerance "
      f"{cert.tolerance['vertex_tolerance_guaranteed']:.3g} {part.units}")
plot_plan(part, mech, plan, out / "plan.png", title=plan.paper_notation())
plot_friction(part, mech, cert.to_dict(), out / "friction.png", mu_available=0.6)

# %% [markdown]
# ## Friction at speed
# Where a roll lands an edge on the upper jaw, the landing's impulse needs more friction than
# the quasi-static bound (`verify/landing.py`): with the part's own inertia almost nothing,
# with the simulation's scaled masses what `simulate` meets.

# %%
need = dynamic_need(build_trajectory(plan, mech, TrajectoryConfig()))
print(f"quasi-static {need.mu_static:.4f}; at speed {need.mu_physical:.4f} (the part's inertia), "
      f"{need.mu_simulated:.4f} (as simulated)")

# %% [markdown]
# ## A Drake simulation and its meshcat replay
# One start, at 1.2 x the need at speed; the replay is one self-contained HTML page, shown
# inline in a notebook.

# %%
sim = simulate_plan(plan, mech, mu=1.2 * need.mu_dynamic, starts=1, meshcat_html=str(out / "replay.html"))
r = sim.report.results[0]
print(f"start {r.theta0:.3f} rad ends in state {r.final_state} (plan: {r.predicted_state}): "
      f"{'OK' if sim.ok else r.failure}; replay {sim.html}")

# %%
# In a notebook the replay shows inline (the page is self-contained: no network needed).
from IPython.display import IFrame  # noqa: E402

IFrame(os.path.relpath(sim.html), width=800, height=450)
