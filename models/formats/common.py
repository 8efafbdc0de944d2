"""Shared pieces of the CAD part-file loaders (format_dxf, format_svg, format_stl).

Each loader is ``(path, units or None, Selector) -> Part`` like the ones in part.py's FORMATS table,
and reads only what fixes the outline: its rings give the part's mass, their hull its contacts.  Units
come from the file where it carries them, or from ``--units``; never a guess.  Errors are
SqueezeRollError with one line that names the file.
"""
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.units import GIVE_UNITS, canonical_unit


def make_outline_part(where, points, units, **kw):
    """A Part from the outline points a loader read (part.make_part, imported late: part.py's
    FORMATS table points at the loaders)."""
    from squeezeroll.models.part import make_part
    return make_part(points, units=units, where=where, **kw)


def resolve_units(where, file_units, given, what):
    """The part's units from the file (``file_units``, canonical or None; ``what`` says where in
    the file they come from) and the units given (``given``); they must agree when both are there."""
    if given is not None:
        given_c = canonical_unit(given, where=f"{where}: the units given")
        if file_units is not None and file_units != given_c:
            raise SqueezeRollError(f"{where}: the file says units {file_units!r} ({what}) but the units "
                                   f"given are {given!r}.")
        return given_c
    if file_units is None:
        raise SqueezeRollError(f"{where}: the file does not say its units ({what}); {GIVE_UNITS}; squeezeroll "
                               "never guesses units.")
    return file_units


def drawing_part(drawing, select, kind):
    """The Part a Selector names in a drawing: ``drawing`` = (where, part units, outlines, notes)
    as a format's reader returns it (outlines: [(layer or None, (k, 2) points, part units)])."""
    from pathlib import Path

    where, part_units, outlines, notes = drawing
    points, which, rings = select_outlines(where, outlines, select)
    part = make_outline_part(where, points, part_units, name=Path(where).stem, rings=rings)
    part.notes[:0] = notes + [f"{kind}: the part is {which}"]
    return part


def select_outlines(where, outlines, select):
    """The points of the outline(s) a Selector names in a drawing.

    outlines: list of (layer name or None, (k, 2) points in part units), numbered as listed.
    Without a selector a drawing with one outline is that outline; with several, an error lists
    them.  Returns ((N, 2) points: the outlines one after another, a note saying what was read,
    the number of points of each outline)."""
    import numpy as np

    from squeezeroll.models.formats.selection import describe_outlines

    if select.cell is not None:
        raise SqueezeRollError(f"{where}: --cell names a cell of a layout (.gds, .oas); a drawing has outlines "
                               f"(--outline N, --layer NAME).")
    chosen = list(enumerate(outlines))
    if select.layer is not None:
        layers = sorted({str(lay) for lay, _ in outlines if lay is not None})
        chosen = [(i, o) for i, o in chosen if o[0] == select.layer]
        if not chosen:
            raise SqueezeRollError(f"{where}: no closed outline on layer {select.layer!r}; the layers with outlines "
                                   f"are {', '.join(map(repr, layers)) or 'none (the format has no layers)'}.")
    if select.outline is not None:
        picked = [(i, o) for i, o in chosen if i == select.outline]
        if not picked:
            raise SqueezeRollError(f"{where}: there is no outline {select.outline}"
                                   + (f" on layer {select.layer!r}" if select.layer is not None else "")
                                   + f"; the outlines are numbered 0 to {len(outlines) - 1} ('squeezeroll info "
                                   f"{where} --list').")
        chosen = picked
    if len(chosen) > 1 and not select.merge:
        raise SqueezeRollError(f"{where}: the drawing has {len(chosen)} closed outlines ({describe_outlines(chosen)}); "
                               f"pick one with --outline N ('squeezeroll info {where} --list') or ask for the hull of "
                               f"all with --merge.")
    points = np.concatenate([o[1] for _, o in chosen])
    which = f"outline {chosen[0][0]}" if len(chosen) == 1 else f"the hull of {len(chosen)} outlines"
    layer = chosen[0][1][0] if len(chosen) == 1 and chosen[0][1][0] is not None else None
    return points, which + (f" (layer {layer!r})" if layer is not None else ""), [len(o[1]) for _, o in chosen]


def drawing_entries(drawing):
    """One models.selection.PartEntry per outline of a drawing (as drawing_part takes it)."""
    from squeezeroll.models.hull import bbox_diagonal, convex_hull
    from squeezeroll.models.formats.selection import PartEntry, Selector

    _, units, outlines, _ = drawing
    out = []
    for i, (layer, pts) in enumerate(outlines):
        try:
            n = len(convex_hull(pts).vertices)
        except SqueezeRollError:
            n = 0  # a degenerate outline: listed, with no hull
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        out.append(PartEntry(selector=Selector(outline=i), where=f"outline {i}" + (f", layer {layer!r}" if layer
                                                                                        is not None else ""),
                             size=bbox_diagonal(pts), vertices=n, centre=tuple(float(c) for c in 0.5 * (lo + hi)),
                             units=units))
    return out
