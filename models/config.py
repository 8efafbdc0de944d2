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
