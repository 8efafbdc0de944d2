"""The Drake scene: the two-jaw gripper and the prism part on a planar joint.

Frames (docs/conventions.md): the world W is the jaw frame, x right, y up, z out of the jaw plane.
The upper jaw (jaw 1) slides along x on the prismatic joint ``upper_jaw_x``; its body frame
origin is the centre of its contact (bottom) face, which stays at y = 0.  The lower jaw
(jaw 0) slides along y on ``lower_jaw_y``; its body origin is the centre of its contact (top)
face, so the joint position is the height of that face.  The part P rides on the
``PlanarJoint`` ``part_planar`` with positions (x, y, theta_WP) of its frame origin in W.

Scene units: Drake does not care which units it computes in, only that they are consistent,
and works best when the part is O(1).  The scene's length unit is the part's unit times a
power of ten, chosen so that the part's bounding-box diagonal is in [1, 10) scene units
(``SceneScale``); mass is kg and time s, so the scene's force unit is kg * (scene length
unit) / s^2 = ``length_unit_m`` newtons (1 uN for a part of a few um, 1 mN for a few mm), and
inertia is kg * (scene length unit)^2.  Everything that crosses the boundary of this module is
in part units (configs, ``pose_scene``) or says its unit; ``SceneScale`` converts.

Gripper and contact settings are the config dataclasses ``GripperConfig`` and
``ContactConfig``; their lengths are part units, and ``None`` picks a size relative to the
part (documented per field).  The gripper model is SDFormat made from a template
(``gripper_sdf_text``); ``models/drake/gripper.sdf`` is the default one (``default_gripper_sdf_text``).
"""
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from squeezeroll.models.drake.prism import part_convex, prism_inertia
from squeezeroll.models.config import ConfigDict, check_one_of, check_positive
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.files import write_atomic
from squeezeroll.models.part import part_diagonal
from squeezeroll.models.units import metres_per

#: The default gripper SDF committed next to this module.
DEFAULT_GRIPPER_SDF = Path(__file__).with_name("gripper.sdf")

#: The largest jaw tilt (rad) a Drake scene builds: a face turned further is no parallel-jaw gripper.
#: (A tolerance class is bounded more tightly, by pose_bands.CLASS_JAW_TILT_MAX_RAD.)
SCENE_JAW_TILT_MAX_RAD = 0.5

CONTACT_MODELS = ("point", "hydroelastic", "hydroelastic_with_fallback")
#: The part's collision geometry: its extruded hull, or a small sphere at each hull vertex.
PART_CONTACTS = ("hull", "vertices")
DISCRETE_APPROXIMATIONS = ("sap", "tamsi", "similar", "lagged")


# ----------------------------------------------------------------------------- configs
@dataclass(frozen=True)
class GripperDims:
    """Resolved jaw box sizes, part units: length (x), thickness (y), width (z)."""
    jaw_length: float
    jaw_thickness: float
    jaw_width: float

    def jaw_volume_m3(self, length_unit_m):
        """One jaw's volume, m^3, for lengths in units of ``length_unit_m`` metres."""
        return self.jaw_length * self.jaw_thickness * self.jaw_width * length_unit_m ** 3


@dataclass(frozen=True)
class GripperConfig(ConfigDict):
    """The two jaws: boxes on prismatic joints with actuators.  Lengths in part units."""
    jaw_length: float | None = None     # part units, along x; None: 10 x the part's bounding-box diagonal
    jaw_thickness: float | None = None  # part units, along y; None: 0.5 x the part's bounding-box diagonal
    jaw_width: float | None = None      # part units, along z (> the part's thickness); None: 2 x the thickness
    jaw_density_kg_m3: float = 2329.0   # kg/m^3, sets the jaws' mass (silicon)
    effort_limit_N: float | None = None  # N, each jaw actuator's force limit; None: unlimited
    upper_jaw_tilt_rad: float = 0.0     # rad, the upper face turned about z (CCW +; docs/conventions.md "Jaw tilt")

    def __post_init__(self):
        for name in ("jaw_length", "jaw_thickness", "jaw_width", "effort_limit_N"):
            check_positive("GripperConfig", name, getattr(self, name), allow_none=True)
        check_positive("GripperConfig", "jaw_density_kg_m3", self.jaw_density_kg_m3)
        if not (isinstance(self.upper_jaw_tilt_rad, (int, float)) and abs(self.upper_jaw_tilt_rad) < SCENE_JAW_TILT_MAX_RAD):
            raise SqueezeRollError(f"GripperConfig: 'upper_jaw_tilt_rad' must be a number of rad below {SCENE_JAW_TILT_MAX_RAD:g} "
                                   f"in size; given {self.upper_jaw_tilt_rad!r}.")

    def resolve(self, part):
        """GripperDims for ``part`` (part units), the ``None`` fields sized from the part."""
        diag = part_diagonal(part)
        dims = GripperDims(
            jaw_length=self.jaw_length if self.jaw_length is not None else 10.0 * diag,
            jaw_thickness=self.jaw_thickness if self.jaw_thickness is not None else 0.5 * diag,
            jaw_width=self.jaw_width if self.jaw_width is not None else 2.0 * part.thickness)
        if dims.jaw_width <= part.thickness:
            raise SqueezeRollError(f"GripperConfig: 'jaw_width' must exceed the part's thickness "
                                   f"{part.thickness:g} {part.units}; given {dims.jaw_width:g}.")
        return dims


@dataclass(frozen=True)
class ContactConfig(ConfigDict):
    """Contact between the jaws and the part (Drake MultibodyPlantConfig and proximity properties)."""
    mu_static: float = 1.0              # Coulomb friction of jaw-part contact, dimensionless
    mu_dynamic: float = 1.0             # dimensionless, <= mu_static
    contact_model: str = "point"        # one of CONTACT_MODELS (Drake's names)
    discrete_contact_approximation: str = "sap"  # one of DISCRETE_APPROXIMATIONS; discrete plants only
    penetration_allowance: float | None = None   # part units; None: 1e-3 x the part's bounding-box diagonal
    stiction_tolerance: float | None = None      # part units / s; None: 1e-4 x the diagonal per second
    hydroelastic_modulus_Pa: float = 1e8  # Pa, the part's compliant hydroelastic modulus (hydroelastic models)
    part_contact: str = "hull"          # one of PART_CONTACTS (point contact only for "vertices")
    vertex_radius: float | None = None  # part units, the spheres of "vertices"; None: 1e-5 x the diagonal

    def __post_init__(self):
        check_positive("ContactConfig", "mu_static", self.mu_static, allow_zero=True)
        check_positive("ContactConfig", "mu_dynamic", self.mu_dynamic, allow_zero=True)
        if self.mu_dynamic > self.mu_static:
            raise SqueezeRollError(f"ContactConfig: 'mu_dynamic' must not exceed 'mu_static' {self.mu_static!r}; "
                                   f"given {self.mu_dynamic!r}.")
        check_one_of("ContactConfig", "contact_model", self.contact_model, CONTACT_MODELS)
        check_one_of("ContactConfig", "discrete_contact_approximation", self.discrete_contact_approximation,
                     DISCRETE_APPROXIMATIONS)
        check_positive("ContactConfig", "penetration_allowance", self.penetration_allowance, allow_none=True)
        check_positive("ContactConfig", "stiction_tolerance", self.stiction_tolerance, allow_none=True)
        check_positive("ContactConfig", "hydroelastic_modulus_Pa", self.hydroelastic_modulus_Pa)
        check_one_of("ContactConfig", "part_contact", self.part_contact, PART_CONTACTS)
        check_positive("ContactConfig", "vertex_radius", self.vertex_radius, allow_none=True)
        if self.part_contact == "vertices" and self.contact_model != "point":
            raise SqueezeRollError(f"ContactConfig: 'part_contact' 'vertices' needs contact_model 'point'; given "
                                   f"{self.contact_model!r}.")


# ----------------------------------------------------------------------------- scale
@dataclass(frozen=True)
class SceneScale:
    """The scene's units: length = part unit / scene_per_part (a power of ten), mass kg, time s.

    part_units: the part's unit.  scene_per_part: scene length units per part unit.
    """
    part_units: str
    scene_per_part: float

    @property
    def length_unit_m(self):
        """Metres per scene length unit."""
        return metres_per(self.part_units) / self.scene_per_part

    @property
    def force_unit_N(self):
        """Newtons per scene force unit (kg * scene length unit / s^2)."""
        return self.length_unit_m

    def length_to_scene(self, x):
        """Part units -> scene units (scalars or arrays)."""
        return np.asarray(x, dtype=float) * self.scene_per_part

    def length_to_part(self, x):
        """Scene units -> part units."""
        return np.asarray(x, dtype=float) / self.scene_per_part

    def force_from_N(self, f_N):
        """Newtons -> scene force units."""
        return np.asarray(f_N, dtype=float) / self.force_unit_N

    def force_to_N(self, f):
        """Scene force units -> newtons."""
        return np.asarray(f, dtype=float) * self.force_unit_N

    def acceleration_to_scene(self, a):
        """Part units / s^2 -> scene length units / s^2."""
        return np.asarray(a, dtype=float) * self.scene_per_part


def scene_scale(part):
    """The SceneScale of ``part``: its diagonal lands in [1, 10) scene units."""
    k = math.floor(math.log10(part_diagonal(part)))
    return SceneScale(part_units=part.units, scene_per_part=10.0 ** (-k))


# ----------------------------------------------------------------------------- gripper SDF
def _box_inertia_xml(mass, lx, ly, lz):
    ixx = mass * (ly * ly + lz * lz) / 12.0
    iyy = mass * (lx * lx + lz * lz) / 12.0
    izz = mass * (lx * lx + ly * ly) / 12.0
    return (f"<ixx>{ixx!r}</ixx><ixy>0</ixy><ixz>0</ixz><iyy>{iyy!r}</iyy><iyz>0</iyz><izz>{izz!r}</izz>")


def _box_pose(y_box, yaw):
    """SDF <pose> text of a jaw box whose face (at y = 0 when untilted) passes through the body
    origin turned by ``yaw`` rad about z: the box centre (0, y_box) turned by yaw."""
    if yaw == 0.0:
        return f"0 {y_box!r} 0 0 0 0"
    return f"{-math.sin(yaw) * y_box!r} {math.cos(yaw) * y_box!r} 0 0 0 {yaw!r}"


def gripper_sdf_text(*, jaw_length, jaw_thickness, jaw_width, jaw_mass_kg, effort_limit=None,
                     mu_static=1.0, mu_dynamic=1.0, unit_note="scene length units", upper_tilt_rad=0.0):
    """SDFormat 1.9 text of the gripper model ``gripper``.

    Lengths in one consistent unit (``unit_note`` says which, for the file's comment), mass in
    kg, inertia kg * unit^2, ``effort_limit`` in kg * unit / s^2 (None: unlimited).  Each
    prismatic joint gets a Drake actuator: Drake's SDF parser adds one for every joint whose
    ``<effort>`` limit is not 0 (a negative value, here -1, means unlimited).  upper_tilt_rad:
    the upper jaw's box (face, collision, visual and inertia) turned by this angle about the
    centre of its face (docs/conventions.md "Jaw tilt"); it still slides along x.
    """
    L, T, W = (float(v) for v in (jaw_length, jaw_thickness, jaw_width))
    effort = -1.0 if effort_limit is None else float(effort_limit)
    inertia = _box_inertia_xml(float(jaw_mass_kg), L, T, W)

    def jaw(name, y_box, color, yaw=0.0):
        geometry = f"<geometry><box><size>{L!r} {T!r} {W!r}</size></box></geometry>"
        pose = _box_pose(y_box, float(yaw))
        return f"""    <link name="{name}">
      <inertial><pose>{pose}</pose><mass>{float(jaw_mass_kg)!r}</mass>
        <inertia>{inertia}</inertia></inertial>
      <collision name="{name}_collision">
        <pose>{pose}</pose>{geometry}
        <drake:proximity_properties>
          <drake:mu_static>{float(mu_static)!r}</drake:mu_static>
          <drake:mu_dynamic>{float(mu_dynamic)!r}</drake:mu_dynamic>
          <drake:rigid_hydroelastic/>
        </drake:proximity_properties>
      </collision>
      <visual name="{name}_visual"><pose>{pose}</pose>{geometry}
        <material><diffuse>{color}</diffuse></material></visual>
    </link>"""

    def joint(name, child, axis):
        return f"""    <joint name="{name}" type="prismatic">
      <parent>world</parent><child>{child}</child>
      <axis><xyz>{axis}</xyz><limit><effort>{effort!r}</effort></limit></axis>
    </joint>"""

    return f"""<?xml version="1.0"?>
<!-- squeezeroll two-jaw gripper (generated by squeezeroll.models.drake.scene.gripper_sdf_text).
     Lengths in {unit_note}; mass kg.  Jaw frames sit at the centre of their contact faces:
     the lower jaw (jaw 0) slides along y, the upper jaw (jaw 1) along x with its face at y = 0. -->
<sdf version="1.9" xmlns:drake="http://drake.mit.edu">
  <model name="gripper">
{jaw("lower_jaw", -0.5 * T, "0.3 0.3 0.35 1")}
{jaw("upper_jaw", 0.5 * T, "0.35 0.3 0.3 1", upper_tilt_rad)}
{joint("lower_jaw_y", "lower_jaw", "0 1 0")}
{joint("upper_jaw_x", "upper_jaw", "1 0 0")}
    <drake:collision_filter_group name="jaws">
      <drake:member>lower_jaw</drake:member>
      <drake:member>upper_jaw</drake:member>
      <drake:ignored_collision_filter_group>jaws</drake:ignored_collision_filter_group>
    </drake:collision_filter_group>
  </model>
</sdf>
"""


def default_gripper_sdf_text():
    """The text of the committed ``models/drake/gripper.sdf``: the default GripperConfig sized for a
    reference part 1 um across (diagonal) and 0.1 um thick, in um (jaws 10 x 0.5 x 0.2 um, silicon)."""
    L, T, W = 10.0, 0.5, 0.2
    mass = GripperConfig().jaw_density_kg_m3 * L * T * W * 1e-18
    return gripper_sdf_text(jaw_length=L, jaw_thickness=T, jaw_width=W, jaw_mass_kg=mass,
                            unit_note="um (the reference part is 1 um across)")


# ----------------------------------------------------------------------------- the scene
@dataclass
class Scene:
    """What ``build_scene`` made.  Lengths inside Drake are scene units (see ``scale``).

    diagram is None when the caller passed its own ``builder`` (then it builds the diagram).
    hull_S: (n, 2) part hull, scene units, part frame.  thickness_S: scene units.
    dims: GripperDims, part units.  inertia: PrismInertia of the part, scene units.
    part_geometry: the hull's collision geometry (None when the part touches by its vertices);
    part_geometries: every collision geometry of the part; contact_radius: part units, how far
    the part's contact surface lies outside its hull (the vertex spheres' radius, or 0).
    """
    plant: object
    scene_graph: object
    diagram: object
    part: object
    scale: SceneScale
    gripper: GripperConfig
    contact: ContactConfig
    dims: GripperDims
    time_step: float
    gripper_instance: object
    part_instance: object
    part_body: object
    lower_jaw_body: object
    upper_jaw_body: object
    part_joint: object
    lower_jaw_joint: object
    upper_jaw_joint: object
    part_geometry: object
    lower_jaw_geometry: object
    upper_jaw_geometry: object
    part_geometries: tuple
    contact_radius: float
    hull_S: np.ndarray
    thickness_S: float
    inertia: object
    notes: list = field(default_factory=list)

    def create_context(self):
        """A default root context (the diagram's, or the plant's when there is no diagram)."""
        return (self.diagram or self.plant).CreateDefaultContext()

    def plant_context(self, context):
        """The plant's (mutable) context: ``context`` itself if it is one, else its subcontext of
        the root context ``context``."""
        if self.diagram is None:
            return context
        try:
            self.plant.ValidateContext(context)
            return context
        except RuntimeError:
            return self.plant.GetMyMutableContextFromRoot(context)


def build_scene(*, part, gripper=GripperConfig(), contact=ContactConfig(), time_step=1e-3,
                gravity_m_s2=(0.0, 0.0, -9.81), builder=None):
    """Build MultibodyPlant + SceneGraph with the gripper and ``part`` on a PlanarJoint.

    time_step: s; 0 makes a continuous plant (posing and the friction program need none).
    gravity_m_s2: (3,) m/s^2, world frame; the default is Earth's gravity out of the jaw plane
    (a gripper working on a horizontal stage), carried by the joints.
    builder: a DiagramBuilder to add to (the caller builds it); None builds a diagram here.
    Returns a Scene.  Raises SqueezeRollError for configs that do not fit the part.
    """
    from pydrake.geometry import AddCompliantHydroelasticProperties, AddContactMaterial, ProximityProperties, Sphere
    from pydrake.math import RigidTransform
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import AddMultibodyPlant, CoulombFriction, MultibodyPlantConfig
    from pydrake.multibody.tree import PlanarJoint
    from pydrake.systems.framework import DiagramBuilder

    if not isinstance(gripper, GripperConfig) or not isinstance(contact, ContactConfig):
        raise SqueezeRollError("build_scene: 'gripper' and 'contact' must be GripperConfig and ContactConfig; "
                               f"given {type(gripper).__name__} and {type(contact).__name__}.")
    check_positive("build_scene", "time_step", time_step, allow_zero=True)
    g = np.asarray(gravity_m_s2, dtype=float)
    if g.shape != (3,) or not np.isfinite(g).all():
        raise SqueezeRollError(f"build_scene: 'gravity_m_s2' must be 3 finite numbers; given {gravity_m_s2!r}.")

    scale = scene_scale(part)
    s = scale.scene_per_part
    diag = part_diagonal(part)
    dims = gripper.resolve(part)
    own_builder = builder is None
    if own_builder:
        builder = DiagramBuilder()
    config = MultibodyPlantConfig(
        time_step=float(time_step),
        penetration_allowance=s * (contact.penetration_allowance if contact.penetration_allowance is not None
                                   else 1e-3 * diag),
        stiction_tolerance=s * (contact.stiction_tolerance if contact.stiction_tolerance is not None
                                else 1e-4 * diag),
        contact_model=contact.contact_model,
        discrete_contact_approximation=contact.discrete_contact_approximation if time_step > 0 else "")
    plant, scene_graph = AddMultibodyPlant(config, builder)

    # Gripper, from the SDF template in scene units.
    jaw_m3 = dims.jaw_volume_m3(metres_per(part.units))
    sdf = gripper_sdf_text(
        jaw_length=s * dims.jaw_length, jaw_thickness=s * dims.jaw_thickness, jaw_width=s * dims.jaw_width,
        jaw_mass_kg=gripper.jaw_density_kg_m3 * jaw_m3,
        effort_limit=None if gripper.effort_limit_N is None else float(scale.force_from_N(gripper.effort_limit_N)),
        mu_static=contact.mu_static, mu_dynamic=contact.mu_dynamic, upper_tilt_rad=gripper.upper_jaw_tilt_rad)
    (gripper_instance,) = Parser(plant).AddModelsFromString(sdf, "sdf")

    # Part: a rigid body with the closed-form inertia of its outline and the extruded hull as Convex geometry.
    part_instance = plant.AddModelInstance("part")
    inertia = prism_inertia(part, length_unit_m=scale.length_unit_m)
    body = plant.AddRigidBody("part", part_instance, inertia.spatial_inertia())
    shape = part_convex(part, length_unit_m=scale.length_unit_m)
    props = ProximityProperties()
    AddContactMaterial(None, None, CoulombFriction(contact.mu_static, contact.mu_dynamic), props)
    if contact.contact_model != "point":
        # Pa = kg / (m s^2) -> kg / (scene unit s^2): multiply by metres per scene unit.
        AddCompliantHydroelasticProperties(0.1 * s * diag, contact.hydroelastic_modulus_Pa * scale.length_unit_m,
                                           props)
    if contact.part_contact == "hull":
        part_geometry = plant.RegisterCollisionGeometry(body, RigidTransform(), shape, "part_collision", props)
        part_geometries = (part_geometry,)
    else:
        # One sphere per vertex at mid-thickness: point contact then touches an edge lying flat on a
        # jaw at both its vertices at once (a single Convex has one deepest point, which hops).
        radius = contact.vertex_radius if contact.vertex_radius is not None else 1e-5 * diag
        part_geometry = None
        part_geometries = tuple(
            plant.RegisterCollisionGeometry(body, RigidTransform([float(v[0]) * s, float(v[1]) * s, 0.0]),
                                            Sphere(s * radius), f"part_vertex_{i}", props)
            for i, v in enumerate(part.hull))
    plant.RegisterVisualGeometry(body, RigidTransform(), shape, "part_visual", np.array([0.55, 0.6, 0.7, 1.0]))
    part_joint = plant.AddJoint(PlanarJoint("part_planar", plant.world_frame(), body.body_frame(),
                                            damping=np.zeros(3)))
    plant.mutable_gravity_field().set_gravity_vector(g / scale.length_unit_m)
    plant.Finalize()
    diagram = builder.Build() if own_builder else None

    lower = plant.GetBodyByName("lower_jaw", gripper_instance)
    upper = plant.GetBodyByName("upper_jaw", gripper_instance)
    return Scene(
        plant=plant, scene_graph=scene_graph, diagram=diagram, part=part, scale=scale, gripper=gripper,
        contact=contact, dims=dims, time_step=float(time_step),
        gripper_instance=gripper_instance, part_instance=part_instance,
        part_body=body, lower_jaw_body=lower, upper_jaw_body=upper, part_joint=part_joint,
        lower_jaw_joint=plant.GetJointByName("lower_jaw_y", gripper_instance),
        upper_jaw_joint=plant.GetJointByName("upper_jaw_x", gripper_instance),
        part_geometry=part_geometry, part_geometries=part_geometries,
        contact_radius=0.0 if part_geometry is not None else float(radius),
        lower_jaw_geometry=plant.GetCollisionGeometriesForBody(lower)[0],
        upper_jaw_geometry=plant.GetCollisionGeometriesForBody(upper)[0],
        hull_S=part.hull * s, thickness_S=part.thickness * s, inertia=inertia)


@dataclass(frozen=True)
class ScenePose:
    """A grasp pose, part units: theta_WP (rad), p_WPo (2,) the part frame's origin in W,
    lower_jaw_y (height of the lower jaw's face), upper_jaw_x, jaw_distance (= d(theta))."""
    theta_WP: float
    p_WPo: np.ndarray
    lower_jaw_y: float
    upper_jaw_x: float
    jaw_distance: float


def grasp_pose(part, theta_WP, *, x_center=0.0, upper_jaw_x=None, upper_tilt_rad=0.0):
    """The grasp at orientation theta_WP (rad), part units: the rotated hull touching the upper
    jaw's face (the line through (upper_jaw_x, 0) turned by ``upper_tilt_rad``; y = 0 untilted)
    from below, its bounding box centred at ``x_center``, the lower jaw's face at its lowest
    point.  upper_jaw_x: the upper jaw's x (default ``x_center``).  jaw_distance: the height of
    the upper contact over the lower face (= d(theta) of Mechanics(hull, upper_tilt_rad))."""
    c, s = math.cos(theta_WP), math.sin(theta_WP)
    P = part.hull @ np.array([[c, s], [-s, c]])  # rows R(theta) @ v
    x_mid = 0.5 * (P[:, 0].max() + P[:, 0].min())
    ux = float(x_center if upper_jaw_x is None else upper_jaw_x)
    P = P + np.array([x_center - x_mid, 0.0])
    n_W = np.array([-math.sin(upper_tilt_rad), math.cos(upper_tilt_rad)])  # the upper face's normal (up)
    i_top = int(np.argmax((P - [ux, 0.0]) @ n_W))
    y_shift = -float((P[i_top] - [ux, 0.0]) @ n_W) / n_W[1]  # lifts the upper contact onto the face
    y_bot = P[:, 1].min() + y_shift
    return ScenePose(theta_WP=float(theta_WP), p_WPo=np.array([x_center - x_mid, y_shift]), lower_jaw_y=float(y_bot),
                     upper_jaw_x=ux, jaw_distance=float(P[i_top, 1] + y_shift - y_bot))


def pose_scene(scene, context, theta_WP, *, x_center=0.0, upper_jaw_x=None):
    """Pose ``scene`` in ``context`` (root or plant context) at the grasp ``grasp_pose`` gives
    (touching the scene's upper jaw face, tilted or not): both jaws touching the part, all
    velocities zero; a part whose contact surface lies ``contact_radius`` outside its hull is
    moved that far off the upper face and the lower jaw as far again.  Lengths in part units.
    Returns ScenePose."""
    pose = grasp_pose(scene.part, theta_WP, x_center=x_center, upper_jaw_x=upper_jaw_x,
                      upper_tilt_rad=scene.gripper.upper_jaw_tilt_rad)
    s = scene.scale.scene_per_part
    pc = scene.plant_context(context)
    tilt = scene.gripper.upper_jaw_tilt_rad
    off = scene.contact_radius * np.array([math.sin(tilt), -math.cos(tilt)])  # the upper face's inward normal
    scene.part_joint.set_pose(pc, s * (np.asarray(pose.p_WPo, dtype=float) + off), pose.theta_WP)
    scene.lower_jaw_joint.set_translation(pc, s * (pose.lower_jaw_y - 2.0 * scene.contact_radius))
    scene.upper_jaw_joint.set_translation(pc, s * pose.upper_jaw_x)
    scene.plant.SetVelocities(pc, np.zeros(scene.plant.num_velocities()))
    return pose


def write_gripper_sdf(path, text=None):
    """Write gripper SDF ``text`` (default: ``default_gripper_sdf_text()``) atomically to ``path``."""
    write_atomic(path, default_gripper_sdf_text() if text is None else text)
    return Path(path)


if __name__ == "__main__":  # regenerate the committed default: python -m squeezeroll.models.drake.scene
    print(write_gripper_sdf(DEFAULT_GRIPPER_SDF))
