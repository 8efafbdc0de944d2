"""Offline review: a simulation recorded into a self-contained meshcat HTML page.

The page is made from the logged motion (simulation.RunLog), so it shows every gripper of a
gang, or every start of a per-start run side by side, however the runs were spread over
processes.  Meshcat is started bound to localhost only (MeshcatParams host="localhost"; its
default listens on every interface), used to build the scene and an animation, and closed
again before this function returns; ``Meshcat.StaticHtml()`` inlines its javascript and the
part's mesh, so the page needs neither a server nor a network.

Shown: each jaw (a box, drawn at most 3 part diagonals long; the simulated jaws are longer; the
upper one turned by the scene's jaw tilt),
the part (the extruded hull), and the contact force on the part at each jaw's contact vertex
as an arrow (from the jaws' measured joint forces: the normal one from the lower jaw, the
tangential one from the upper jaw, which quasi-statically act at both contacts).  A banner
above the scene names the phase that is running (kind, operation, what the jaws do) and
tracks the animation's clock; a legend lists the grippers with their start and outcome.
Lengths in the scene are the simulation's scene units (SimulationSetup.scale).
"""
import html
import json
import math

import numpy as np

from squeezeroll.models.part import part_diagonal
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.files import write_atomic

#: Meshcat path of the recorded scene.
ROOT = "/squeezeroll"
#: Colours (rgba).
PART_RGBA = (0.35, 0.55, 0.85, 1.0)
JAW_RGBA = (0.55, 0.55, 0.58, 1.0)
FORCE_RGBA = (0.9, 0.2, 0.1, 1.0)
#: Drawn jaw length, in part diagonals.
JAW_DRAWN_DIAGONALS = 3.0
#: Length of the arrow of a force equal to the preload, in part diagonals.
ARROW_DIAGONALS_PER_PRELOAD = 0.5


def _rigid(p, angle=0.0):
    from pydrake.math import RigidTransform, RotationMatrix
    return RigidTransform(RotationMatrix.MakeZRotation(float(angle)), np.asarray(p, dtype=float))


def start_meshcat():
    """A Meshcat server bound to localhost only (its default host listens on every interface)."""
    from pydrake.geometry import Meshcat, MeshcatParams
    return Meshcat(MeshcatParams(host="localhost"))


def layout(count, width, height):
    """(count, 2) grid offsets (scene units) for ``count`` grippers of the given footprint."""
    cols = max(1, math.ceil(math.sqrt(count)))
    k = np.arange(count)
    return np.column_stack([(k % cols) * width, -(k // cols) * height])


def record_html(path, traj, setup, runs, *, title, fps=30.0, forces=True):
    """Write the meshcat page of ``runs`` (list of (label, RunLog, outcome text)) to ``path``.

    traj: the JawTrajectory played; setup: its SimulationSetup (scene scale).  Returns the
    number of bytes written.  Meshcat runs on localhost only, for this call only.
    """
    from pydrake.geometry import Box, Rgba

    from squeezeroll.models.drake.prism import part_convex
    if not runs:
        raise SqueezeRollError("record_html: there is no simulated run to record.")
    part = traj.part
    s = setup.scale.scene_per_part
    diag = part_diagonal(part) * s
    dims = setup.gripper.resolve(part)
    jaw_len = min(dims.jaw_length * s, JAW_DRAWN_DIAGONALS * diag)
    jaw_thk = min(dims.jaw_thickness * s, 0.3 * diag)
    jaw_w = dims.jaw_width * s
    tilt = setup.gripper.upper_jaw_tilt_rad
    travel = max(float(np.abs(log.upper_x).max()) for _, log, _ in runs) * s  # the upper jaws' excursion
    width = jaw_len + 2.0 * travel + 0.5 * diag
    height = (traj.d_max - traj.y_open) * s + 2.5 * jaw_thk + 0.5 * diag
    offsets, span = _centred_layout(len(runs), width, height)
    meshcat = start_meshcat()
    try:
        convex = part_convex(part, length_unit_m=setup.scale.length_unit_m)
        arrow_w = 0.04 * diag
        front = 0.6 * jaw_w  # arrows in front of the jaws (the part's z out of the plane faces the camera)
        meshcat.SetTransform(ROOT, _jaw_plane_to_world())
        for k, (label, log, _) in enumerate(runs):
            root = f"{ROOT}/gripper_{k:02d}"
            meshcat.SetTransform(root, _rigid([offsets[k, 0], offsets[k, 1], 0.0]))
            meshcat.SetObject(f"{root}/part/shape", convex, Rgba(*PART_RGBA))
            meshcat.SetObject(f"{root}/lower_jaw/shape", Box(jaw_len, jaw_thk, jaw_w), Rgba(*JAW_RGBA))
            meshcat.SetTransform(f"{root}/lower_jaw/shape", _rigid([0.0, -0.5 * jaw_thk, 0.0]))
            meshcat.SetObject(f"{root}/upper_jaw/shape", Box(jaw_len, jaw_thk, jaw_w), Rgba(*JAW_RGBA))
            meshcat.SetTransform(f"{root}/upper_jaw/shape", _rigid(  # its face turned by the jaw tilt
                [-math.sin(tilt) * 0.5 * jaw_thk, math.cos(tilt) * 0.5 * jaw_thk, 0.0], tilt))
            if forces:
                for j in ("lower", "upper"):
                    meshcat.SetObject(f"{root}/force_{j}/arrow/bar", Box(1.0, arrow_w, arrow_w), Rgba(*FORCE_RGBA))
                    meshcat.SetTransform(f"{root}/force_{j}/arrow/bar", _rigid([0.5, 0.0, 0.0]))
        meshcat.StartRecording(frames_per_second=fps, set_visualizations_while_recording=False)
        frame_t = np.arange(0.0, traj.duration + 0.5 / fps, 1.0 / fps)
        hull = part.hull * s
        N = setup.preload
        for k, (label, log, _) in enumerate(runs):
            root = f"{ROOT}/gripper_{k:02d}"
            idx = np.minimum(np.searchsorted(log.times, frame_t), len(log.times) - 1)
            for t, i in zip(frame_t, idx):
                t = float(t)
                px, py, th = log.part_x[i] * s, log.part_y[i] * s, log.theta[i]
                meshcat.SetTransform(f"{root}/part", _rigid([px, py, 0.0], th), t)
                meshcat.SetTransform(f"{root}/lower_jaw", _rigid([0.0, log.lower_y[i] * s, 0.0]), t)
                meshcat.SetTransform(f"{root}/upper_jaw", _rigid([log.upper_x[i] * s, 0.0, 0.0]), t)
                if not forces:
                    continue
                c, sn = math.cos(th), math.sin(th)
                V = hull @ np.array([[c, sn], [-sn, c]]) + [px, py]
                fl = float(setup.force_to_scene(log.lower_force_N[i]))   # y-force on the lower jaw
                fu = float(setup.force_to_scene(log.upper_force_N[i]))   # x-force on the upper jaw
                for j, (p, f) in (("lower", (V[np.argmin(V[:, 1])], (fu, -fl))),
                                  ("upper", (V[np.argmax(V[:, 1])], (-fu, fl)))):
                    mag = math.hypot(*f)
                    on = mag > 1e-3 * N
                    length = max(ARROW_DIAGONALS_PER_PRELOAD * diag * mag / N, 1e-9)
                    meshcat.SetTransform(f"{root}/force_{j}/arrow",
                                         _rigid([p[0], p[1], front], math.atan2(f[1], f[0])), t)
                    meshcat.SetProperty(f"{root}/force_{j}/arrow", "scale", [length, 1.0, 1.0], t)
                    meshcat.SetProperty(f"{root}/force_{j}/arrow", "visible", bool(on), t)
        meshcat.StopRecording()
        meshcat.PublishRecording()
        _set_camera(meshcat, span)
        page = meshcat.StaticHtml()
    finally:
        del meshcat  # stops its server
    page = _add_overlay(page, traj, runs, title)
    write_atomic(path, page)
    return len(page.encode())


def _jaw_plane_to_world():
    """Meshcat is z-up: the jaw plane (x right, y up) is turned into its x-z plane, facing the 2-D camera."""
    from pydrake.math import RigidTransform, RotationMatrix
    return RigidTransform(RotationMatrix.MakeXRotation(math.pi / 2), np.zeros(3))


def _centred_layout(count, width, height):
    """Grid offsets (scene units) with the layout's centre at the origin, a little below it to
    clear the banner, and the height ``span`` of the view that shows it all."""
    offsets = layout(count, width, height)
    lo = offsets.min(axis=0) - [0.5 * width, 0.8 * height]
    hi = offsets.max(axis=0) + [0.5 * width, 0.2 * height]
    span = max(hi[1] - lo[1], 0.75 * (hi[0] - lo[0])) * 1.3
    return offsets - 0.5 * (lo + hi) - [0.0, 0.06 * span], span


def _set_camera(meshcat, span):
    """A 2-D orthographic view of the jaw plane (screen right = +x, up = +y), centred on the
    origin, ``span`` high.  Meshcat keeps the view's left edge and height and fits the width to
    the window: the layout is centred in a 4:3 window and fits any wider one."""
    from pydrake.math import RigidTransform
    # The default 2-D camera looks along +y from -y with +z up: it sees the jaw plane turned as above.
    half_w = 0.5 * span * 4.0 / 3.0
    meshcat.Set2dRenderMode(RigidTransform([0.0, -10.0 * span, 0.0]), -half_w, half_w, -0.5 * span, 0.5 * span)


def _add_overlay(page, traj, runs, title):
    """Insert the phase banner and the legend, driven by the animation clock, before </body>."""
    phases = [{"t0": ph.t0, "t1": ph.t1, "text": f"phase {ph.index + 1}/{len(traj.phases)} — {ph.kind}"
               + (f", operation {ph.op + 1}" if ph.op is not None else "") + f": {ph.label}"}
              for ph in traj.phases]
    legend = "".join(f"<li>{html.escape(label)} — {html.escape(outcome)}</li>" for label, _, outcome in runs)
    overlay = f"""
<div id="squeezeroll-banner" style="position:fixed;left:0;top:0;right:320px;z-index:10;padding:6px 10px;
 font:14px/1.35 sans-serif;background:rgba(255,255,255,0.88);border-bottom:1px solid #999">
 <div style="font-weight:bold">{html.escape(title)}</div>
 <div id="squeezeroll-phase">phase: (press play in Animations)</div>
 <details><summary>grippers ({len(runs)}) and phases ({len(traj.phases)})</summary>
 <ol style="margin:2px 0 2px 18px;padding:0;font-size:12px">{legend}</ol>
 <ol style="margin:2px 0 2px 18px;padding:0;font-size:12px">{"".join(
        f"<li>{p['t0']:.2f}-{p['t1']:.2f} s: {html.escape(p['text'])}</li>" for p in phases)}</ol></details>
</div>
<script>
(function() {{
  const phases = {json.dumps(phases)};
  const el = document.getElementById("squeezeroll-phase");
  function update() {{
    const a = (typeof viewer !== "undefined") ? viewer.animator : null;
    const t = (a && a.actions && a.actions.length) ? a.actions.reduce((m, x) => Math.max(m, x.time), 0.0) : 0.0;
    let p = phases[phases.length - 1];
    for (const q of phases) {{ if (t < q.t1) {{ p = q; break; }} }}
    el.textContent = "t = " + t.toFixed(2) + " s   " + p.text;
    requestAnimationFrame(update);
  }}
  requestAnimationFrame(update);
}})();
</script>
"""
    at = page.rfind("</body>")
    if at < 0:
        raise SqueezeRollError("meshcat's page has no </body>; cannot add the phase banner.")
    return page[:at] + overlay + page[at:]
