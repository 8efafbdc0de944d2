"""Friction a grasp needs: the contact-wrench program on the Drake scene, and its closed form.

For a posed scene (``squeezeroll.models.drake.scene``) the contacts come from the geometry in
SceneGraph: the part's Convex hull vertices (posed through the QueryObject) that touch each
jaw's contact face.  A vertex of the prism outline is a segment along z, so it gives the two
3-D points at z = -/+ thickness/2; an edge flat on a jaw gives its two end vertices, four
points.  Each point C_i takes a force f_Ci_W = fn_i n_i + ft_i from its jaw (n_i the jaw's face
normal into the part) inside the Coulomb cone ``||ft_i|| <= mu (fn_i + a_i)``, where a_i >= 0
is the adhesion (pull-in) share of that point.  Quasi-static equilibrium is
``sum_i J_Ci^T f_Ci + tau_g = 0`` on the part's PlanarJoint velocities (J_Ci from
``CalcJacobianTranslationalVelocity``), with the lower jaw's generalized force from its
contacts equal to the preload N (its total normal force).  The least such mu is found by
bisection on feasibility problems (second-order cones; Drake MathematicalProgram + Clarabel,
or cvxpy) with a certified bracket: mu_hi has a solution that was checked independently
(equilibrium projected exactly, cones to 1e-12), mu_lo has none.  A solver failure counts as
infeasible, never as feasible.  Each feasibility test is posed as a margin problem (maximise
s with every cone shrunk by s), which stays well conditioned at the bound where the bare
feasibility problem degenerates; only the checked solution decides.

Units: scene units inside (lengths ~ the part's size, forces in the scene's force unit =
``scene.scale.force_unit_N`` newtons); ``FrictionOptions.gravity`` is in part units / s^2 and
``preload_N`` and ``adhesion_N`` in newtons, converted to the scene's units here.  Angles rad.  The plant's own gravity field
is not used (the default one is out of the jaw plane and does no work on the planar joint).

Rolls, which pose this program along their motion, are in roll_friction.py.
"""
import math
import time
from dataclasses import asdict, dataclass

import numpy as np

from squeezeroll.models.config import ConfigDict
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.hull import bbox_diagonal

#: Standard gravity, m/s^2.
G_M_S2 = 9.80665

#: Cone and equality tolerance of the independent feasibility check (scaled forces).
CHECK_TOL = 1e-12
#: A margin problem's optimum below -MARGIN_CERT (scaled forces) counts as certified infeasible.
MARGIN_CERT = 1e-7
SOLVERS = ("drake", "cvxpy")


# ----------------------------------------------------------------------------- options
@dataclass(frozen=True)
class FrictionOptions(ConfigDict):
    """Options of the friction program.  Forces in newtons, accelerations in part units / s^2."""
    preload_N: float = 1e-6             # N: total normal force of the lower jaw (> 0; 1 uN)
    gravity: tuple = (0.0, 0.0)         # part units / s^2, jaw frame (in the jaw plane): acceleration on the part
    adhesion_N: float = 0.0             # N: pull-in force each jaw can exert, split over its points
    mu_cap: float = 1e3                 # dimensionless: above this, report "not achievable" (inf)
    rel_tol: float = 5e-7               # relative width of the final bracket [mu_lo, mu_hi]
    interior_samples: int = 4           # samples inside each roll phase when gravity or adhesion is on
    refine: bool = True                 # 1-D maximisation around a worst interior sample
    solver: str = "drake"               # "drake" (MathematicalProgram + Clarabel) or "cvxpy" (+ Clarabel)

    def __post_init__(self):
        def bad(name, want):
            raise SqueezeRollError(f"FrictionOptions: '{name}' must be {want}; given {getattr(self, name)!r}.")
        if not _finite(self.preload_N) or self.preload_N <= 0:
            bad("preload_N", "a positive force (N)")
        if not _finite(self.adhesion_N) or self.adhesion_N < 0:
            bad("adhesion_N", "a non-negative force (N)")
        try:
            g = np.asarray(self.gravity, dtype=float)
        except (TypeError, ValueError):
            g = None
        if g is None or g.shape != (2,) or not np.isfinite(g).all() or isinstance(self.gravity, (str, bytes)):
            bad("gravity", "two finite numbers (part units / s^2, jaw frame)")
        object.__setattr__(self, "gravity", (float(g[0]), float(g[1])))
        if not _finite(self.mu_cap) or self.mu_cap <= 0:
            bad("mu_cap", "a positive number")
        if not _finite(self.rel_tol) or not 0 < self.rel_tol < 0.1:
            bad("rel_tol", "a number in (0, 0.1)")
        if not isinstance(self.interior_samples, int) or isinstance(self.interior_samples, bool) or \
                self.interior_samples < 0:
            bad("interior_samples", "a non-negative integer")
        if self.solver not in SOLVERS:
            bad("solver", f"one of {', '.join(SOLVERS)}")

    def to_dict(self):
        d = asdict(self)
        d["gravity"] = list(self.gravity)
        return d

    @classmethod
    def from_loads(cls, units, *, gravity_deg=None, adhesion_uN=0.0, preload_uN=1.0):
        """The options of the loads as a user states them: standard gravity in the jaw plane
        pointing ``gravity_deg`` from +x (None: no gravity), forces in uN; a part in ``units``."""
        from squeezeroll.models.units import metres_per

        gravity = (0.0, 0.0)
        if gravity_deg is not None:
            a = math.radians(gravity_deg)
            g = G_M_S2 / metres_per(units)  # part units / s^2
            gravity = (g * math.cos(a), g * math.sin(a))
        return cls(preload_N=preload_uN * 1e-6, adhesion_N=adhesion_uN * 1e-6, gravity=gravity)

    @property
    def loads(self):
        """True when gravity or adhesion act (the need may then peak inside a roll phase)."""
        return self.adhesion_N > 0 or any(self.gravity)


def _finite(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


# ----------------------------------------------------------------------------- contacts
@dataclass(frozen=True)
class Contacts:
    """Contact points of a posed scene.  m points; scene units, world (jaw) frame.

    jaw: (m,) 0 lower, 1 upper.  vertex: (m,) hull vertex index.  p_WC: (m, 3) points on the
    part.  n_W: (m, 3) unit normals of the jaw faces, pointing into the part.  t1_W, t2_W:
    (m, 3) the face's tangents (t1 along the jaw, in the jaw plane; t2 along z).
    signed_distance: (2,) SceneGraph's signed distance part-to-jaw (lower, upper), scene units.
    """
    jaw: np.ndarray
    vertex: np.ndarray
    p_WC: np.ndarray
    n_W: np.ndarray
    t1_W: np.ndarray
    t2_W: np.ndarray
    signed_distance: np.ndarray


def find_contacts(scene, context, *, dtheta_sign=0, touch_tol=1e-6, tie_tol=1e-9):
    """Contacts of the posed ``scene`` from its SceneGraph geometry.

    dtheta_sign: 0 keeps every touching vertex (an edge flat on a jaw is a line contact, its two
    end vertices); +1 / -1 keeps, on each jaw, the touching vertex that stays in contact when
    the part turns by a small dtheta of that sign (the contacts "valid just past" an edge
    orientation in that direction).  touch_tol, tie_tol: relative to the part's size.
    Raises SqueezeRollError when a jaw does not touch the part or touches it off its face.
    """
    plant = scene.plant
    pc = scene.plant_context(context)
    query = plant.get_geometry_query_input_port().Eval(pc)
    inspector = query.inspector()
    size = bbox_diagonal(scene.hull_S)
    # Part vertices: Drake's hull of the Convex shape, posed by SceneGraph.
    hull = inspector.GetShape(scene.part_geometry).GetConvexHull()
    p_GV = np.array([hull.vertex(i) for i in range(hull.num_vertices())])
    p_BV = _apply(inspector.GetPoseInFrame(scene.part_geometry), p_GV)
    p_WV = _apply(query.GetPoseInWorld(scene.part_geometry), p_GV)
    dist2 = ((p_BV[:, None, :2] - scene.hull_S[None, :, :]) ** 2).sum(axis=2)
    vertex_of = dist2.argmin(axis=1)
    centre_W = p_WV.mean(axis=0)
    out = {k: [] for k in ("jaw", "vertex", "p", "n", "t1", "t2")}
    signed = []
    for j, (gid, name) in enumerate([(scene.lower_jaw_geometry, "lower"), (scene.upper_jaw_geometry, "upper")]):
        X_WJ = query.GetPoseInWorld(gid)
        R = X_WJ.rotation().matrix()
        o = X_WJ.translation()
        box = inspector.GetShape(gid)
        half = 0.5 * np.array([box.width(), box.depth(), box.height()])
        n = R[:, 1] if np.dot(centre_W - o, R[:, 1]) > 0 else -R[:, 1]
        face = o + half[1] * n
        d = (p_WV - face) @ n
        dmin = float(d.min())
        if abs(dmin) > touch_tol * size:
            state = "is apart from" if dmin > 0 else "penetrates"
            raise SqueezeRollError(f"contact: the {name} jaw must touch the part (|gap| <= {touch_tol * size:.3g} scene "
                                   f"units); it {state} it by {abs(dmin):.3g}.")
        sup = np.flatnonzero(d <= dmin + tie_tol * size)
        if dtheta_sign:
            # A turn by dtheta moves point p by dtheta z x (p - c): towards the jaw by
            # -dtheta (p . (n x z)) + const; the vertex that moves in most stays in contact.
            key = np.sign(dtheta_sign) * (p_WV[sup] @ np.cross(n, [0.0, 0.0, 1.0]))
            sup = sup[vertex_of[sup] == vertex_of[sup[int(np.argmin(key))]]]
        local = (p_WV[sup] - o) @ R
        if (np.abs(local[:, 0]) > half[0] * (1 + 1e-12)).any() or (np.abs(local[:, 2]) > half[2] * (1 + 1e-12)).any():
            raise SqueezeRollError(f"contact: the part must touch the {name} jaw on its face; it touches beyond "
                                   f"the jaw's length or width.")
        for i in sup:
            out["jaw"].append(j)
            out["vertex"].append(int(vertex_of[i]))
            out["p"].append(p_WV[i])
            out["n"].append(n)
            out["t1"].append(R[:, 0])
            out["t2"].append(R[:, 2])
        signed.append(query.ComputeSignedDistancePairClosestPoints(scene.part_geometry, gid).distance)
    return Contacts(jaw=np.array(out["jaw"]), vertex=np.array(out["vertex"]), p_WC=np.array(out["p"]),
                    n_W=np.array(out["n"]), t1_W=np.array(out["t1"]), t2_W=np.array(out["t2"]),
                    signed_distance=np.array(signed))


def _apply(X, p):
    """Rigid transform X applied to rows of p ((k, 3))."""
    return p @ X.rotation().matrix().T + X.translation()


# ----------------------------------------------------------------------------- the program
@dataclass(frozen=True)
class FrictionBound:
    """The least friction coefficient of one configuration.

    mu: the certified value (= mu_hi; inf when not achievable below ``mu_cap``).
    mu_lo, mu_hi: the bracket (mu_lo infeasible or 0, mu_hi feasible).  lo_certified: mu_lo's
    infeasibility came from a solver infeasibility certificate (not a numerical failure).
    achievable: mu <= mu_cap.  n_solves: feasibility problems solved; time_s: wall time.
    """
    mu: float
    mu_lo: float
    mu_hi: float
    achievable: bool
    lo_certified: bool
    n_solves: int
    time_s: float

    @property
    def ms_per_solve(self):
        return 1e3 * self.time_s / max(self.n_solves, 1)


class FrictionProgram:
    """The friction program of one posed configuration (built once, solved for many mu).

    Variables per contact point i: u_i = fn_i + a_i and g_i = ft_i / mu (2 tangential
    components), in the cone ||g_i|| <= u_i; the equalities ``(A_u + mu A_g) z = b`` are the
    part's equilibrium (3 rows) and the preload (1 row).  Forces are scaled by ``force_scale``.
    """

    def __init__(self, scene, context, contacts, options=None):
        from pydrake.multibody.tree import JacobianWrtVariable
        options = options or FrictionOptions()
        self.options = options
        self.contacts = contacts
        plant = scene.plant
        pc = scene.plant_context(context)
        world = plant.world_frame()
        m = len(contacts.jaw)
        self.num_contacts = m
        S = slice(scene.part_joint.velocity_start(), scene.part_joint.velocity_start() + 3)

        def jacobian(body, p_W):
            X_WB = plant.EvalBodyPoseInWorld(pc, body)
            p_B = (p_W - X_WB.translation()) @ X_WB.rotation().matrix()
            return plant.CalcJacobianTranslationalVelocity(pc, JacobianWrtVariable.kV, body.body_frame(),
                                                           p_B.T, world, world)

        J = jacobian(scene.part_body, contacts.p_WC).reshape(m, 3, -1)[:, :, S]  # (m, 3, 3): J_Ci for part dofs
        lower = np.flatnonzero(contacts.jaw == 0)
        vl = scene.lower_jaw_joint.velocity_start()
        e = np.zeros((m, 3))  # velocity of the lower jaw's point at C_i per unit jaw joint velocity
        if len(lower):
            e[lower] = jacobian(scene.lower_jaw_body, contacts.p_WC[lower]).reshape(len(lower), 3, -1)[:, :, vl]
        # Gravity: m g at the centre of mass, g in the jaw plane (part units / s^2 -> scene).
        g_W = np.zeros(3)
        g_W[:2] = scene.scale.acceleration_to_scene(options.gravity)
        mass = scene.part_body.default_mass()
        p_Bcm = scene.part_body.CalcCenterOfMassInBodyFrame(pc)
        X_WB = plant.EvalBodyPoseInWorld(pc, scene.part_body)
        J_cm = jacobian(scene.part_body, (X_WB.multiply(p_Bcm))[None, :])[:, S]
        tau_g = J_cm.T @ (mass * g_W)
        self.f_gravity_W, self.p_Wcm = mass * g_W, X_WB.multiply(p_Bcm)
        # Adhesion: each jaw's pull-in split equally over its points; forces in scene units.
        preload = float(scene.scale.force_from_N(options.preload_N))
        adhesion = float(scene.scale.force_from_N(options.adhesion_N))
        self.preload = preload
        a = np.zeros(m)
        for j in (0, 1):
            idx = np.flatnonzero(contacts.jaw == j)
            if len(idx):
                a[idx] = adhesion / len(idx)
        # Assemble A_u, A_g (4 x 3m), b (4); z = [u_0, g_01, g_02, u_1, ...].
        A_u = np.zeros((4, 3 * m))
        A_g = np.zeros((4, 3 * m))
        b = np.zeros(4)
        b[:3] = -tau_g
        b[3] = preload
        for i in range(m):
            n, t1, t2 = contacts.n_W[i], contacts.t1_W[i], contacts.t2_W[i]
            A_u[:3, 3 * i] = J[i].T @ n
            A_g[:3, 3 * i + 1] = J[i].T @ t1
            A_g[:3, 3 * i + 2] = J[i].T @ t2
            A_u[3, 3 * i] = e[i] @ n
            A_g[3, 3 * i + 1] = e[i] @ t1
            A_g[3, 3 * i + 2] = e[i] @ t2
            b[:3] += a[i] * A_u[:3, 3 * i]
            b[3] += a[i] * A_u[3, 3 * i]
        self.force_scale = max(preload, float(np.linalg.norm(tau_g)), adhesion)
        self.A_u, self.A_g, self.b = A_u, A_g, b / self.force_scale
        self.tau_g = tau_g
        self.adhesion_per_point = a
        self.n_solves = 0
        self.solve_time_s = 0.0
        self._last_z = None
        self._oracle = (_DrakeOracle if options.solver == "drake" else _CvxpyOracle)(self)

    def A(self, mu):
        return self.A_u + mu * self.A_g

    def check(self, mu, z):
        """Independent check of a solver's z at mu: project onto the equalities exactly, then
        require every cone to hold to CHECK_TOL.  Returns the projected z or None."""
        if z is None or not np.isfinite(z).all():
            return None
        A = self.A(mu)
        dz, *_ = np.linalg.lstsq(A, self.b - A @ z, rcond=None)
        if np.linalg.norm(dz) > 1e-6 * (1.0 + np.linalg.norm(z)):
            return None
        z = z + dz
        if np.linalg.norm(A @ z - self.b) > CHECK_TOL * (1.0 + np.linalg.norm(self.b)):
            return None
        Z = z.reshape(self.num_contacts, 3)
        if (np.linalg.norm(Z[:, 1:], axis=1) - Z[:, 0] > CHECK_TOL * (1.0 + np.abs(Z[:, 0]))).any():
            return None
        return z

    def feasible(self, mu):
        """True when forces inside the cones of coefficient ``mu`` hold the part (checked)."""
        return self._feasible_cert(mu)[0]

    def _feasible_cert(self, mu):
        t0 = time.perf_counter()
        ok, certified = self._oracle(float(mu))
        self.solve_time_s += time.perf_counter() - t0
        self.n_solves += 1
        return ok, certified

    def force_record(self, mu):
        """A checked solution at mu as plain numbers for an outside check (scene units, jaw plane):
        the contact points, normals into the part, tangents along the jaws, forces on the part,
        each point's adhesion, which points are on the lower jaw, gravity on the part and where
        it acts, and the preload.  None when mu is not feasible."""
        f = self.forces(mu)
        if f is None:
            return None
        c = self.contacts
        return {"mu": float(mu), "p_WC": c.p_WC[:, :2].tolist(), "n_W": c.n_W[:, :2].tolist(),
                "t_W": c.t1_W[:, :2].tolist(), "f_C_W": f[:, :2].tolist(), "adhesion": self.adhesion_per_point.tolist(),
                "lower": (c.jaw == 0).tolist(), "f_gravity_W": self.f_gravity_W[:2].tolist(),
                "p_Wcm": self.p_Wcm[:2].tolist(), "preload": self.preload}

    def forces(self, mu):
        """Contact forces f_Ci_W ((m, 3), scene force units) of a checked solution at mu, or None."""
        ok, _ = self._oracle(float(mu))
        z = self._last_z if ok else None
        if z is None:
            return None
        Z = z.reshape(self.num_contacts, 3) * self.force_scale
        c = self.contacts
        return ((Z[:, 0] - self.adhesion_per_point)[:, None] * c.n_W + mu * (Z[:, 1:2] * c.t1_W + Z[:, 2:3] * c.t2_W))

    def bound(self, *, infeasible_at=0.0):
        """Bisection for the least mu (FrictionBound).  ``infeasible_at``: a mu already known to
        be infeasible (a lower end for the bracket; 0 tests mu = 0 first)."""
        t0 = time.perf_counter()
        n0 = self.n_solves
        opts = self.options
        cap = opts.mu_cap

        def result(mu, lo, hi, achievable, lo_cert):
            return FrictionBound(mu=mu, mu_lo=lo, mu_hi=hi, achievable=achievable, lo_certified=lo_cert,
                                 n_solves=self.n_solves - n0, time_s=time.perf_counter() - t0)

        ok, cert = self._feasible_cert(cap)
        if not ok:
            return result(math.inf, cap, math.inf, False, cert)
        lo, lo_cert, hi = float(infeasible_at), False, cap
        if lo <= 0.0:
            ok, lo_cert = self._feasible_cert(0.0)
            if ok:
                return result(0.0, 0.0, 0.0, True, False)
            lo = 0.0
        while hi - lo > opts.rel_tol * hi and hi > 1e-12:
            mid = math.sqrt(lo * hi) if lo > 0 else hi / 16.0
            ok, cert = self._feasible_cert(mid)
            if ok:
                hi = mid
            else:
                lo, lo_cert = mid, cert
        return result(hi, lo, hi, True, lo_cert)


class _DrakeOracle:
    """Feasibility at mu with Drake MathematicalProgram + ClarabelSolver (built once).

    It solves the margin problem: maximise s subject to ``||g_i|| <= u_i - s`` (s <= 1) and the
    equalities, which stays well posed at the bound (s* = 0 there) where the bare feasibility
    problem degenerates; mu is feasible when the returned z passes ``FrictionProgram.check``.
    """

    def __init__(self, problem):
        from pydrake.solvers import ClarabelSolver, MathematicalProgram
        self.p = problem
        prog = MathematicalProgram()
        z = prog.NewContinuousVariables(3 * problem.num_contacts, "z")
        s = prog.NewContinuousVariables(1, "s")
        A = np.array([[1.0, 0.0, 0.0, -1.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]])
        for i in range(problem.num_contacts):
            prog.AddLorentzConeConstraint(A, np.zeros(3), np.concatenate([z[3 * i:3 * i + 3], s]))
        self.eq = prog.AddLinearEqualityConstraint(problem.A(1.0), problem.b, z)
        prog.AddLinearCost(np.array([-1.0]), 0.0, s)
        prog.AddBoundingBoxConstraint(-np.inf, 1.0, s)
        self.prog, self.z, self.s = prog, z, s
        self.solver = ClarabelSolver()

    def __call__(self, mu):
        self.eq.evaluator().UpdateCoefficients(self.p.A(mu), self.p.b)
        result = self.solver.Solve(self.prog, None, None)
        if not result.is_success():
            self.p._last_z = None
            return False, False
        z = self.p.check(mu, result.GetSolution(self.z))
        self.p._last_z = z
        return z is not None, z is None and float(result.GetSolution(self.s)[0]) < -MARGIN_CERT


class _CvxpyOracle:
    """The same margin problem with cvxpy (mu a Parameter, DPP, compiled once) + Clarabel."""

    def __init__(self, problem):
        import cvxpy as cp
        self.cp = cp
        self.p = problem
        self.z = cp.Variable(3 * problem.num_contacts)
        self.s = cp.Variable()
        self.mu = cp.Parameter(nonneg=True)
        cons = [cp.SOC(self.z[3 * i] - self.s, self.z[3 * i + 1:3 * i + 3]) for i in range(problem.num_contacts)]
        cons += [problem.A_u @ self.z + self.mu * (problem.A_g @ self.z) == problem.b, self.s <= 1.0]
        self.prob = cp.Problem(cp.Maximize(self.s), cons)

    def __call__(self, mu):
        import warnings
        cp = self.cp
        self.mu.value = mu
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # inaccurate solutions are rejected below
                self.prob.solve(solver=cp.CLARABEL)
        except cp.error.SolverError:
            self.p._last_z = None
            return False, False
        if self.prob.status != cp.OPTIMAL:
            self.p._last_z = None
            return False, self.prob.status == cp.INFEASIBLE
        z = self.p.check(mu, self.z.value)
        self.p._last_z = z
        return z is not None, z is None and float(self.s.value) < -MARGIN_CERT


def min_friction(scene, context, *, dtheta_sign=0, options=None):
    """FrictionBound of the configuration posed in ``context`` (see ``find_contacts``)."""
    contacts = find_contacts(scene, context, dtheta_sign=dtheta_sign)
    return FrictionProgram(scene, context, contacts, options).bound()


def min_friction_at(scene, theta_WP, *, dtheta_sign=0, options=None, context=None):
    """Pose ``scene`` at orientation theta_WP (rad; ``pose_scene``) and return its FrictionBound."""
    from squeezeroll.models.drake.scene import pose_scene
    context = context if context is not None else scene.create_context()
    pose_scene(scene, context, theta_WP)
    return min_friction(scene, context, dtheta_sign=dtheta_sign, options=options)
