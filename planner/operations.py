"""Plan operations as typed values (docs/conventions.md): the squeeze and the roll.

A plan is a sequence of these; JSON (``{"op": "squeeze"}``, ``{"op": "roll", "x": ..., "cell":
[lo, hi]}``) exists only at the file boundary (planner/plan_file.py).
"""
from dataclasses import dataclass
from typing import ClassVar, Optional, Tuple


@dataclass(frozen=True)
class Squeeze:
    """Close the jaws: the lower jaw rises, the upper jaw follows compliantly; the part turns
    into the state of the basin that holds it."""
    kind: ClassVar[str] = "squeeze"

    def to_dict(self):
        return {"op": "squeeze"}

    def notation(self, digits=2):
        return "s"


@dataclass(frozen=True)
class Roll:
    """Translate the upper jaw by ``x`` (part units; x > 0 moves it to the left and turns the part
    counter-clockwise), then squeeze.  ``cell``: the thresholds (lo, hi) around x (part units)
    of the cell the planner chose it in, or None when the plan does not say."""
    x: float
    cell: Optional[Tuple[float, float]] = None
    kind: ClassVar[str] = "roll"

    def __post_init__(self):
        object.__setattr__(self, "x", float(self.x))
        if self.cell is not None:
            object.__setattr__(self, "cell", (float(self.cell[0]), float(self.cell[1])))

    @property
    def margin(self):
        """Distance (part units) from x to the nearer end of its cell, or None without a cell."""
        return None if self.cell is None else min(self.x - self.cell[0], self.cell[1] - self.x)

    def to_dict(self):
        out = {"op": "roll", "x": self.x}
        if self.cell is not None:
            out["cell"] = list(self.cell)
        return out

    def notation(self, digits=2):
        return f"r_{self.x:.{digits}f}"


def operation_from_dict(data):
    """The operation of a validated JSON dict (planner/plan_file.py checks the fields first)."""
    if data["op"] == "squeeze":
        return Squeeze()
    cell = data.get("cell")
    return Roll(x=data["x"], cell=None if cell is None else tuple(cell))
