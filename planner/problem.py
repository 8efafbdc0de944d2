"""A planning problem: a part's mechanics under a start convention, a roll set and a stroke.

It owns what the search needs to know about the part: the classes (states modulo the
part's mechanical symmetry, ``num_classes`` of them (``mq`` in the arithmetic), class c represented by state c), the arc table,
and every distinct roll from a set of orientations with its cell, margin and placement.
"""
import dataclasses
import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from squeezeroll.models.config import check_one_of
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.rollsets import (cells_of_thresholds, exact_cells, keeps_margin, paper_roll_set,
                                         threshold_gaps, threshold_matrix, usable_cells)
from squeezeroll.models.wells import squeeze_spread
from squeezeroll.models.symmetry import class_states, hull_symmetry_order, margin_resolution, mechanical_symmetry_order
from squeezeroll.planner.arcs import ArcTable

STARTS = ("any", "edges")
ROLL_SETS = ("exact", "paper")
PLACEMENTS = ("middle", "inner")


@dataclass
class Problem:
    """What to plan: a part's mechanics, a start convention, a roll set and a stroke (part units)."""
    mech: Mechanics
    start: str = "any"
    roll_set: str = "exact"
    stroke: float = None
    name: str = "part"
    #: Where a roll sits in its cell: "middle" (largest margin) or "inner" (the end nearer
    #: x = 0 less ``min_margin``: the least travel and the least friction at that margin).
    placement: str = "middle"
    #: Smallest jaw-error margin a roll may have (part units); narrower cells are not used.
    min_margin: float = 0.0
    #: Wells shallower than this (part units) are unreliable: a squeeze ending in one may end in
    #: a neighbour instead (models/wells.py); 0: every well holds.
    min_well_depth: float = 0.0
    #: Tables of the mechanics alone that criteria of later stages build once (verify.friction_objective's
    #: FrictionTable under "friction_table"), so that the planner never imports them; ``variant``
    #: shares them (a variant has the same mechanics).
    caches: dict = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self):
        check_one_of("Problem", "start", self.start, STARTS)
        check_one_of("Problem", "roll_set", self.roll_set, ROLL_SETS)
        if self.stroke is None:
            self.stroke = self.mech.X_rev
        if not (isinstance(self.stroke, (int, float)) and math.isfinite(self.stroke) and self.stroke > 0):
            raise SqueezeRollError(f"Problem: stroke must be a positive length; given {self.stroke!r}.")
        self.stroke = float(self.stroke)
        check_one_of("Problem", "placement", self.placement, PLACEMENTS)
        if not (math.isfinite(self.min_margin) and self.min_margin >= 0):
            raise SqueezeRollError(f"Problem: min_margin must be a length >= 0; given {self.min_margin!r}.")
        if 0 < self.min_margin < self.margin_resolution:
            raise SqueezeRollError(
                f"{self.name}: a jaw-error margin of {self.min_margin:.3g} is below what the mechanics resolve for "
                f"this part ({self.margin_resolution:.3g}, part units); ask for a margin of at least that.")
        if not (math.isfinite(self.min_well_depth) and self.min_well_depth >= 0):
            raise SqueezeRollError(f"Problem: min_well_depth must be a length >= 0; given {self.min_well_depth!r}.")
        if self.placement == "inner" and self.min_margin <= 0:
            raise SqueezeRollError("Problem: placing rolls at the inner end of their cells needs min_margin > 0 "
                                   "(a roll on a threshold has no defined outcome).")

    #: Each cached value (functools.cached_property) and the fields it depends on besides ``mech``;
    #: ``variant`` hands it on to a problem that agrees on them.
    SHARED_CACHES = {"mechanical_symmetry_order": (), "symmetry_order": (), "margin_resolution": (),
                     "probes": ("roll_set", "stroke"), "class_thresholds": ("stroke",), "spread": ("min_well_depth",),
                     "arcs": ("roll_set", "stroke", "min_margin", "min_well_depth")}

    def variant(self, **changes):
        """The same part's problem with some fields changed (``dataclasses.replace``), sharing every
        cached value that does not depend on them: one symmetry computation and one arc table for
        several start conventions."""
        other = dataclasses.replace(self, caches=self.caches if "mech" not in changes else {}, **changes)
        for name, depends in self.SHARED_CACHES.items():
            if name in self.__dict__ and all(getattr(other, f) == getattr(self, f) for f in depends):
                other.__dict__[name] = self.__dict__[name]
        return other

    @property
    def window(self):
        """Largest |x| the search considers: the stroke, or X_rev if less.  Roll outcomes repeat
        with period X_rev (a full turn), so a cell beyond it repeats one within it at a larger
        |x|: never a better margin, travel or friction."""
        return min(self.stroke, self.mech.X_rev)

    @cached_property
    def margin_resolution(self):
        """Smallest jaw-error margin (part units) the mechanics resolve (models/symmetry.py)."""
        return margin_resolution(self.mech, self.mechanical_symmetry_order)

    @cached_property
    def symmetry_order(self):
        """Geometric k-fold rotational symmetry of the hull."""
        return hull_symmetry_order(self.mech.hull)

    @cached_property
    def mechanical_symmetry_order(self):
        """Mechanical symmetry order: d(theta + 2 pi / g) = d(theta)."""
        return mechanical_symmetry_order(self.mech)

    @property
    def num_classes(self):
        """Number of classes (states modulo the mechanical symmetry)."""
        return self.mech.num_states // self.mechanical_symmetry_order

    @cached_property
    def probes(self):
        """The paper's roll translations within the stroke, or None for the exact set."""
        if self.roll_set == "exact":
            return None
        p = paper_roll_set(self.mech)
        return p[np.abs(p) <= self.window]

    @cached_property
    def spread(self):
        """(left, right) classes a squeeze ending in each class may miss it by (models/wells.py), or
        None when every well is reliable."""
        return squeeze_spread(self.mech, self.min_well_depth, self.num_classes) if self.min_well_depth > 0 else None

    @cached_property
    def arcs(self):
        return ArcTable(self.mech, self.num_classes, self.window, self.probes, self.min_margin, self.spread)

    def image_members(self, images):
        """(C, num_classes) bool: the classes each roll (a row of ``images``, the class each F value lands
        in) may end in, the unreliable wells' neighbours included."""
        C = len(images)
        member = np.zeros((C, self.num_classes), dtype=bool)
        rows = np.repeat(np.arange(C), images.shape[1])
        cols = images.ravel()
        member[rows, cols] = True
        if self.spread is not None:
            left, right = self.spread
            for k in range(1, int(max(left.max(), right.max())) + 1):
                for ext, sign in ((left, -1), (right, 1)):
                    sel = ext[cols] >= k
                    member[rows[sel], np.mod(cols[sel] + sign * k, self.num_classes)] = True
        return member

    def states_of(self, classes):
        """Sorted state ids of a set of classes."""
        g = self.mechanical_symmetry_order
        return np.sort(np.array([s for c in np.asarray(classes, dtype=int) for s in class_states(self.mech.num_states, g, c)],
                                dtype=int))

    @cached_property
    def class_thresholds(self):
        """(num_classes, Q) thresholds of each class's representative state, covering the stroke."""
        return threshold_matrix(self.mech, self.mech.state_F[: self.num_classes], -self.window, self.window)

    def steps_from(self, F_values, classes=None):
        """Every distinct roll from a set of F values ``F_values``: (x, lo, hi, margin, images).

        classes: the class ids when the F_values are those of class representatives (their
        thresholds are cached).  images: (C, P) class of each F value after each roll.
        """
        mech = self.mech
        if self.probes is None:
            if classes is None:
                cells = exact_cells(mech, F_values, self.window)
            else:
                cells = cells_of_thresholds(mech, self.class_thresholds[classes], self.window)
            x, lo, hi, margin = cells.x, cells.lo, cells.hi, cells.margin
            if self.placement == "inner":
                x = np.where(lo >= 0, lo + self.min_margin, hi - self.min_margin)
                margin = np.full(len(x), self.min_margin)  # by construction; x - lo would round with |x|
            keep = usable_cells(lo, hi, self.min_margin, self.window)
        else:
            x = self.probes
            below, above = threshold_gaps(mech, F_values, x)
            lo, hi, margin = x - below, x + above, np.minimum(below, above)
            keep = keeps_margin(margin, self.min_margin, mech.X_rev)
        x, lo, hi, margin = x[keep], lo[keep], hi[keep], margin[keep]
        images = np.mod(mech.basin(F_values[None, :] + x[:, None]), self.num_classes)
        return x, lo, hi, margin, images

    @property
    def edge_F_values(self):
        return self.mech.edge_F

    @property
    def all_classes(self):
        return np.arange(self.num_classes)

    def edges_start_is_goal(self):
        """True when every edge orientation is already a state of one class (empty plan)."""
        return self.num_classes == 1 and len(self.mech.edge_theta) == self.mech.num_states
