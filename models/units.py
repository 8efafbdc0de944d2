"""Length units a part file may declare.  Nothing guesses a unit: an unknown one is an error."""
from squeezeroll.models.errors import SqueezeRollError

#: Metres per unit, keyed by the spelling accepted in part files.
METRES_PER_UNIT = {
    "nm": 1e-9,
    "um": 1e-6,
    "µm": 1e-6,
    "μm": 1e-6,
    "mm": 1e-3,
    "cm": 1e-2,
    "m": 1.0,
    "mil": 25.4e-6,
    "in": 25.4e-3,
}

#: Canonical spelling of each accepted unit.
CANONICAL = {"µm": "um", "μm": "um"}


#: How to give a part file's units, for the loaders' errors: the library's argument and the CLI's flag.
GIVE_UNITS = "give its units (the units argument; --units on the command line: nm, um, mm, cm, m, mil, in)"


def canonical_unit(unit, *, where):
    """Return the canonical spelling of ``unit``; raise SqueezeRollError naming ``where``."""
    if unit is None or unit == "":
        raise SqueezeRollError(
            f"{where}: 'units' is required (one of {', '.join(sorted(set(METRES_PER_UNIT) - set(CANONICAL)))}); "
            "none given, and squeezeroll never guesses units.")
    if not isinstance(unit, str) or unit.strip() not in METRES_PER_UNIT:
        raise SqueezeRollError(
            f"{where}: 'units' must be one of {', '.join(sorted(set(METRES_PER_UNIT) - set(CANONICAL)))}; given {unit!r}.")
    unit = unit.strip()
    return CANONICAL.get(unit, unit)


def metres_per(unit):
    """Metres in one ``unit`` (a canonical or accepted spelling)."""
    return METRES_PER_UNIT[unit]
