"""The prism part as a Drake model: its extruded hull for contact, the mass and inertia of its
extruded outline, and its SDF + OBJ files.

Frames: the part's body frame P is the part frame of the part file (docs/conventions.md), with z
out of the jaw plane and the prism's mid-plane at z = 0, so its two caps lie at
z = -thickness/2 and z = +thickness/2.

Units: every function takes ``length_unit_m``, the metres in one length unit of its output
(1.0 for SI, ``metres_per(part.units)`` for the part's own units, the scene's unit in
``drake_scene``).  Mass is always kg and inertia kg * (output length unit)^2; the density is
the part's ``density_kg_m3``.  Mass and inertia are closed form from the outline's area and
second moments (no mesh integration; the outline, not the hull: a non-convex part's own mass
and centre of mass): for the prism of thickness h over the region A,
``m = rho h |A|``, ``I_zz = rho h int (x^2 + y^2) dA``, ``I_xx = rho h int y^2 dA + m h^2 / 12``,
``I_xy = -rho h int x y dA`` (Drake's sign convention for products of inertia).
"""
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.files import write_all_atomic
from squeezeroll.models.mass import outline_moments
from squeezeroll.models.units import canonical_unit, metres_per


def _scale(part, length_unit_m):
    """Output length units per part unit."""
    if not (length_unit_m > 0 and np.isfinite(length_unit_m)):
        raise SqueezeRollError(f"{part.source or part.name}: the model's length unit must be a positive number "
                               f"of metres; given {length_unit_m!r}.")
    return metres_per(part.units) / length_unit_m


@dataclass(frozen=True)
class PrismInertia:
    """Mass properties of the prism part.

    mass_kg: kg.  p_PoPcm_P: (3,) centre of mass in P, output length units.
    I_PPo_P: (3, 3) rotational inertia about Po, expressed in P, kg * (output unit)^2.
    I_PPcm_P: (3, 3) the same about the centre of mass.
    """
    mass_kg: float
    p_PoPcm_P: np.ndarray
    I_PPo_P: np.ndarray
    I_PPcm_P: np.ndarray

    def spatial_inertia(self):
        """Drake ``SpatialInertia`` M_PPo_P (about Po, expressed in P)."""
        from pydrake.multibody.tree import RotationalInertia, SpatialInertia
        I = self.I_PPcm_P
        return SpatialInertia.MakeFromCentralInertia(
            self.mass_kg, self.p_PoPcm_P,
            RotationalInertia(I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]))


def prism_inertia(part, *, length_unit_m):
    """Closed-form mass and inertia of the part's own outline extruded (holes and every polygon
    of it; models/mass.py), not of its hull (see the module docstring)."""
    s = _scale(part, length_unit_m)
    h = part.thickness * s
    mom = outline_moments([ring * s for ring in part.outline])
    rho = part.density_kg_m3 * length_unit_m ** 3  # kg per cubic output unit
    m = rho * h * mom.area
    zz = m * h * h / 12.0
    Ixx = rho * h * mom.Syy + zz
    Iyy = rho * h * mom.Sxx + zz
    Izz = rho * h * (mom.Sxx + mom.Syy)
    Ixy = -rho * h * mom.Sxy
    I_o = np.array([[Ixx, Ixy, 0.0], [Ixy, Iyy, 0.0], [0.0, 0.0, Izz]])
    c = np.array([mom.centroid[0], mom.centroid[1], 0.0])
    # Parallel-axis theorem: I_o = I_cm + m (|c|^2 E - c c^T).
    I_cm = I_o - m * (np.dot(c, c) * np.eye(3) - np.outer(c, c))
    return PrismInertia(mass_kg=float(m), p_PoPcm_P=c, I_PPo_P=I_o, I_PPcm_P=I_cm)


def prism_vertices(part, *, length_unit_m):
    """(2n, 3) vertices of the extruded hull in P, output length units: the n hull vertices at
    z = -thickness/2 (rows 0..n-1), then the same at z = +thickness/2 (rows n..2n-1)."""
    s = _scale(part, length_unit_m)
    n = part.n
    h2 = 0.5 * part.thickness * s
    xy = np.vstack([part.hull, part.hull]) * s
    z = np.concatenate([np.full(n, -h2), np.full(n, h2)])
    return np.column_stack([xy, z])


def prism_obj_text(part, *, length_unit_m):
    """Wavefront OBJ text of the extruded hull: triangles, outward-facing (counter-clockwise)."""
    V = prism_vertices(part, length_unit_m=length_unit_m)
    n = part.n
    lines = [f"# squeezeroll prism part {part.name!r}: {n}-gon hull extruded by its thickness",
             f"# length unit: {length_unit_m!r} m; part frame, caps at z = -/+ thickness/2"]
    lines += [f"v {x!r} {y!r} {z!r}" for x, y, z in V.tolist()]
    faces = []
    for i in range(1, n - 1):  # caps: fans (the hull is convex)
        faces.append((0, i + 1, i))          # bottom, normal -z
        faces.append((n, n + i, n + i + 1))  # top, normal +z
    for i in range(n):  # sides: edge i from vertex i to i+1, normal outward
        j = (i + 1) % n
        faces.append((i, j, n + j))
        faces.append((i, n + j, n + i))
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in faces]
    return "\n".join(lines) + "\n"


def part_convex(part, *, length_unit_m):
    """Drake ``Convex`` shape of the extruded hull (in memory, from the same OBJ text)."""
    from pydrake.common import MemoryFile
    from pydrake.geometry import Convex, InMemoryMesh
    text = prism_obj_text(part, length_unit_m=length_unit_m)
    return Convex(InMemoryMesh(mesh_file=MemoryFile(text, ".obj", f"{safe_name(part.name)}.obj")), 1.0)


def safe_name(name):
    """A file-stem and SDF-name safe spelling of a part name."""
    s = re.sub(r"[^A-Za-z0-9_.-]+", "_", str(name)).strip("._")
    return s or "part"


def part_sdf_text(part, *, obj_uri, length_unit_m):
    """SDFormat 1.9 text of a one-link model of the part (no joint): inertial from
    ``prism_inertia``, collision and visual the OBJ at ``obj_uri`` declared convex."""
    inertia = prism_inertia(part, length_unit_m=length_unit_m)
    I = inertia.I_PPcm_P.tolist()  # plain floats: numpy's repr is not SDF
    c = inertia.p_PoPcm_P.tolist()
    name = safe_name(part.name)
    return f"""<?xml version="1.0"?>
<!-- squeezeroll part model of {name}: units {part.units}, thickness {part.thickness!r} {part.units},
     density {part.density_kg_m3!r} kg/m^3.  Lengths in units of {length_unit_m!r} m, mass kg,
     inertia kg*unit^2 about the centre of mass.  Frame: the part file's frame, mid-plane z = 0. -->
<sdf version="1.9" xmlns:drake="http://drake.mit.edu">
  <model name="{name}">
    <link name="part">
      <inertial>
        <pose>{c[0]!r} {c[1]!r} 0 0 0 0</pose>
        <mass>{float(inertia.mass_kg)!r}</mass>
        <inertia>
          <ixx>{I[0][0]!r}</ixx><ixy>{I[0][1]!r}</ixy><ixz>0</ixz>
          <iyy>{I[1][1]!r}</iyy><iyz>0</iyz><izz>{I[2][2]!r}</izz>
        </inertia>
      </inertial>
      <collision name="collision">
        <geometry><mesh><uri>{obj_uri}</uri><drake:declare_convex/></mesh></geometry>
      </collision>
      <visual name="visual">
        <geometry><mesh><uri>{obj_uri}</uri></mesh></geometry>
        <material><diffuse>0.55 0.6 0.7 1</diffuse></material>
      </visual>
    </link>
  </model>
</sdf>
"""


@dataclass(frozen=True)
class PartModelPaths:
    """The files ``write_part_model`` wrote."""
    sdf: Path
    obj: Path


def write_part_model(part, out_dir, *, length_unit="m"):
    """Write ``<name>.sdf`` and ``<name>.obj`` of ``part`` to ``out_dir`` (created if missing).

    length_unit: the files' length unit (a part-file unit name; default SI metres, what an SDF
    reader expects).  Both files land together or not at all (models/files.write_all_atomic).
    Returns PartModelPaths.  Raises SqueezeRollError when ``out_dir`` cannot be used.
    """
    unit = canonical_unit(length_unit, where="write_part_model length_unit")
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise SqueezeRollError(f"{out}: the output must be a directory; a file is there.")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SqueezeRollError(f"{out}: cannot create the output directory ({exc.__class__.__name__}).") from None
    stem = safe_name(part.name)
    paths = PartModelPaths(sdf=out / f"{stem}.sdf", obj=out / f"{stem}.obj")
    texts = {paths.obj: prism_obj_text(part, length_unit_m=metres_per(unit)),
             paths.sdf: part_sdf_text(part, obj_uri=paths.obj.name, length_unit_m=metres_per(unit))}
    try:
        write_all_atomic(texts)
    except OSError as exc:
        raise SqueezeRollError(f"{out}: cannot write the part model ({exc.__class__.__name__}).") from None
    return paths
