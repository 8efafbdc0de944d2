"""Shared pieces of the CAD part-file loaders (format_dxf, format_svg, format_stl).

Each loader is ``(path, units or None) -> Part`` like the ones in part.py's LOADERS table,
and reads only what fixes the outline: the hull is all that matters to the gripper.  Units
come from the file where it carries them, or from ``--units``; never a guess.  Errors are
SqueezeRollError with one line that names the file.
"""
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.units import canonical_unit


def make_outline_part(where, points, units, **kw):
    """A Part from the outline points a loader read (part.make_part, imported late: part.py's
    LOADERS table points at the loaders)."""
    from squeezeroll.models.part import make_part
    return make_part(points, units=units, where=where, **kw)


def resolve_units(where, file_units, given, what):
    """The part's units from the file (``file_units``, canonical or None; ``what`` says where in
    the file they come from) and ``--units`` (``given``); they must agree when both are there."""
    if given is not None:
        given_c = canonical_unit(given, where="--units")
        if file_units is not None and file_units != given_c:
            raise SqueezeRollError(f"{where}: the file says units {file_units!r} ({what}) but --units says "
                                   f"{given!r}.")
        return given_c
    if file_units is None:
        raise SqueezeRollError(f"{where}: the file does not say its units ({what}); give --units (nm, um, mm, "
                               "cm, m, mil, in); squeezeroll never guesses units.")
    return file_units
