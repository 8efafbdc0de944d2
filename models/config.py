"""Config dataclasses of every stage (Drake's scenario-dataclass style): shared validation and
JSON round trips.  A config records exactly what produced a result."""
import math
from dataclasses import asdict, fields

from squeezeroll.models.errors import SqueezeRollError


def check_positive(cls, name, value, *, allow_none=False, allow_zero=False):
    """Validate a config field: a finite number > 0 (>= 0 with allow_zero; None with allow_none),
    else a SqueezeRollError naming the config class and the field."""
    if value is None and allow_none:
        return
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value) and \
        (value >= 0 if allow_zero else value > 0)
    if not ok:
        want = "a non-negative" if allow_zero else "a positive"
        extra = " or null" if allow_none else ""
        raise SqueezeRollError(f"{cls}: '{name}' must be {want} number{extra}; given {value!r}.")


def check_one_of(cls, name, value, choices):
    """Validate a config field against its ``choices``, else a SqueezeRollError naming the config
    class, the field and every choice."""
    if value not in choices:
        raise SqueezeRollError(f"{cls}: '{name}' must be one of {', '.join(choices)}; given {value!r}.")


class ConfigDict:
    """to_dict / from_dict for the flat config dataclasses (JSON-ready; unknown keys rejected)."""

    def to_dict(self):
        return asdict(self)

    @classmethod
    def from_dict(cls, data, *, where=None):
        where = where or cls.__name__
        if not isinstance(data, dict):
            raise SqueezeRollError(f"{where}: must be an object of {cls.__name__} fields; given {type(data).__name__}.")
        names = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - names)
        if unknown:
            raise SqueezeRollError(f"{where}: unknown {cls.__name__} field(s) {unknown}; use {sorted(names)}.")
        return cls(**cls._decode(dict(data), where))

    @classmethod
    def _decode(cls, data, where):
        """The constructor's keywords from a JSON object's fields (a nested config decoded here)."""
        return data


#: The longest stroke a plan may ask for, in full revolutions X_rev (outcomes are periodic in X_rev).
MAX_STROKE_REVS = 16


def check_against_part(mech, units, *, stroke=None, jaw_error=0.0, names=("'stroke'", "'jaw_error'")):
    """Refuse the numbers whose meaningful range depends on the part (``mech``, in ``units``), before
    any work grows with them: a stroke (None: X_rev) above MAX_STROKE_REVS x X_rev, a jaw error of
    X_rev / 2 or more (a roll off by half a revolution may end anywhere).  ``names`` are the two as
    the caller calls them (options or fields)."""
    if stroke is not None and stroke > MAX_STROKE_REVS * mech.X_rev * (1 + 1e-9):  # as printed, 6 digits
        raise SqueezeRollError(f"{names[0]} must be at most {MAX_STROKE_REVS} x X_rev = "
                               f"{MAX_STROKE_REVS * mech.X_rev:.6g} {units} for this part (outcomes repeat with period "
                               f"X_rev); given {stroke:g}.")
    if jaw_error >= mech.X_rev / 2:
        raise SqueezeRollError(f"{names[1]} must be less than X_rev / 2 = {mech.X_rev / 2:.6g} {units} for this part "
                               f"(a roll off by half a revolution may end anywhere); given {jaw_error:g}.")
