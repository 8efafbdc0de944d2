"""Configuration of jaw trajectories: motion limits and the grasp/compliance settings.

Lengths are in the part's units, time in s, forces in N.  ``None`` picks a value relative to
the part's size (the diagonal of its hull's bounding box, ``diag``), documented per field, so
that one config serves a 5 um part and a 5 mm part alike; ``resolve`` turns a config into
numbers for one part.

Why the defaults (measured in Drake, reports/simulation_agreement.md): the quasi-static
mechanics assume no inertia.  At 0.25 diag / s a rolled part lands on its next edge gently
enough that the least friction a simulated roll needs is the quasi-static bound within 2.2 %;
at 1 diag / s an edge landing that raises the need costs up to 25 % more friction for an
instant (verify/landing.py models it).  The compliant axes' damping (15 % of the preload at
vmax) keeps a squeezed part turning slowly enough that a vertex landing on the compliant upper
jaw does not throw it off both jaws (at 7.5 %, 4 of 12 starts of a 6-gon's plan were thrown
past their state; 10 % was the least that held them), and a squeeze lasts as long as the
quasi-static roll to its state takes against that damping (jaw_trajectory.squeeze_time).
"""
import math
from dataclasses import dataclass, field

from squeezeroll.models.config import ConfigDict, check_one_of, check_positive
from squeezeroll.models.part import part_diagonal
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.trajectories.profiles import PROFILE_KINDS

#: Defaults relative to the part's diagonal: per s, per s^2, per s^3.
DEFAULT_VMAX_PER_DIAG = 0.25
DEFAULT_AMAX_PER_DIAG = 2.0
DEFAULT_JMAX_PER_DIAG = 20.0


@dataclass(frozen=True)
class TrajectoryLimits(ConfigDict):
    """Limits of every commanded jaw motion, part units per s, s^2, s^3 (None: relative to the
    part's diagonal, per field), and the profile kind (profiles.PROFILE_KINDS)."""
    vmax: float | None = None   # part units / s; None: 0.25 x diag per s
    amax: float | None = None   # part units / s^2; None: 2 x diag per s^2
    jmax: float | None = None   # part units / s^3; None: 20 x diag per s^3
    profile: str = "scurve"     # "scurve" (time-optimal under the limits) or "minjerk"

    def __post_init__(self):
        for name in ("vmax", "amax", "jmax"):
            check_positive("TrajectoryLimits", name, getattr(self, name), allow_none=True)
        check_one_of("TrajectoryLimits", "profile", self.profile, PROFILE_KINDS)

    def resolve(self, part):
        """(vmax, amax, jmax) in part units for ``part``."""
        diag = part_diagonal(part)
        return (self.vmax if self.vmax is not None else DEFAULT_VMAX_PER_DIAG * diag,
                self.amax if self.amax is not None else DEFAULT_AMAX_PER_DIAG * diag,
                self.jmax if self.jmax is not None else DEFAULT_JMAX_PER_DIAG * diag)


@dataclass(frozen=True)
class TrajectoryConfig(ConfigDict):
    """The jaw motion around a plan.  Lengths part units (None: relative to diag), time s, force N.

    preload_N: the compliant lower jaw's force during rolls and a squeeze's push (the grip
    force).  guarded_speed_fraction: the speed at which a squeeze's push closes a free gap (its
    damper stops it there), as a fraction of vmax.  damping_fraction: a compliant axis's viscous
    damping, as the force at vmax over the preload.  landing_allowance: each roll comes to rest
    wherever an edge landing flat on the upper (held) jaw, from an orientation the plan puts
    before it, would need more friction at speed than (1 + landing_allowance) x the plan's
    quasi-static need (with the part's own masses or the default simulation's:
    dynamic_need.binding_landings); landing at rest, it has no impulse (verify/landing.py).
    None: the rolls never stop.
    """
    limits: TrajectoryLimits = field(default_factory=TrajectoryLimits)
    preload_N: float = 1e-6             # N, grip force (a compliant jaw's preload; a squeeze's push)
    clearance: float | None = None      # part units, open gap beyond the part's widest width; None: 0.2 x diag
    approach_margin: float | None = None  # part units, approach ends this far above the widest width; None: 0.02 x diag
    settle_s: float = 0.3               # s, hold after every motion for the compliant axis to settle
    guarded_speed_fraction: float = 1.0  # dimensionless, squeeze speed / vmax
    damping_fraction: float = 0.15      # dimensionless, compliant damping force at vmax / preload
    roll_vmax: tuple | None = None      # part units / s, each roll's speed limit in plan order (<= vmax); None: vmax
    landing_allowance: float | None = 0.0  # a roll stops where a landing would need > (1 + this) x the plan's need; None: never

    def __post_init__(self):
        if not isinstance(self.limits, TrajectoryLimits):
            raise SqueezeRollError(f"TrajectoryConfig: 'limits' must be TrajectoryLimits; given "
                                   f"{type(self.limits).__name__}.")
        check_positive("TrajectoryConfig", "preload_N", self.preload_N)
        for name in ("clearance", "approach_margin"):
            check_positive("TrajectoryConfig", name, getattr(self, name), allow_none=True)
        check_positive("TrajectoryConfig", "settle_s", self.settle_s, allow_zero=True)
        check_positive("TrajectoryConfig", "damping_fraction", self.damping_fraction, allow_zero=True)
        if self.roll_vmax is not None:
            try:
                speeds = tuple(float(v) for v in self.roll_vmax)
            except (TypeError, ValueError):
                raise SqueezeRollError(f"TrajectoryConfig: 'roll_vmax' must be a list of speeds (part units / s); "
                                       f"given {self.roll_vmax!r}.") from None
            for v in speeds:
                check_positive("TrajectoryConfig", "roll_vmax", v)
            object.__setattr__(self, "roll_vmax", speeds)
        check_positive("TrajectoryConfig", "landing_allowance", self.landing_allowance, allow_zero=True, allow_none=True)
        g = self.guarded_speed_fraction
        if not (isinstance(g, (int, float)) and not isinstance(g, bool) and math.isfinite(g) and 0 < g <= 1):
            raise SqueezeRollError(f"TrajectoryConfig: 'guarded_speed_fraction' must be in (0, 1]; given {g!r}.")

    def to_dict(self):
        return {"limits": self.limits.to_dict(), "preload_N": self.preload_N, "clearance": self.clearance,
                "approach_margin": self.approach_margin, "settle_s": self.settle_s,
                "guarded_speed_fraction": self.guarded_speed_fraction, "damping_fraction": self.damping_fraction,
                "roll_vmax": None if self.roll_vmax is None else list(self.roll_vmax),
                "landing_allowance": self.landing_allowance}

    @classmethod
    def _decode(cls, data, where):
        if "limits" in data:
            data["limits"] = TrajectoryLimits.from_dict(data["limits"], where=f"{where}: limits")
        return data


@dataclass(frozen=True)
class ResolvedTrajectoryConfig:
    """A TrajectoryConfig in numbers for one part: lengths part units, s, N; damping N s / part unit."""
    vmax: float
    amax: float
    jmax: float
    profile: str
    preload_N: float
    clearance: float
    approach_margin: float
    settle_s: float
    guarded_vmax: float
    damping_N_s: float   # N s per part unit: a compliant axis's viscous damping
    diag: float


def resolve(config, part):
    """ResolvedTrajectoryConfig of ``config`` for ``part``."""
    diag = part_diagonal(part)
    vmax, amax, jmax = config.limits.resolve(part)

    def rel(value, fraction):
        return value if value is not None else fraction * diag
    return ResolvedTrajectoryConfig(
        vmax=vmax, amax=amax, jmax=jmax, profile=config.limits.profile, preload_N=config.preload_N,
        clearance=rel(config.clearance, 0.2), approach_margin=rel(config.approach_margin, 0.02),
        settle_s=config.settle_s,
        guarded_vmax=config.guarded_speed_fraction * vmax,
        damping_N_s=config.damping_fraction * config.preload_N / vmax, diag=diag)
