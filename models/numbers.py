"""Numbers for people: the one formatter every printed line and report page uses."""
import math
import numbers


def fmt(x, digits=6):
    """``x`` to ``digits`` significant figures, as text: ``-`` for None, ``yes``/``no`` for a
    bool, an integer as it is, ``inf``/``-inf``, and exact rationals or decimals (the checker's)
    rounded like floats.  The unit is the caller's to append."""
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, numbers.Integral):
        return str(int(x))
    if hasattr(x, "__float__"):
        v = float(x)
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        text = f"{v:.{digits}g}"
        return "0" if text in ("-0", "0") else text
    return str(x)
