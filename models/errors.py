"""The project's error type, for every bad input a user can give (and its one refinement)."""


class SqueezeRollError(ValueError):
    """A user-facing error: one line, the file first, then what was wanted and what was given.

    The command line prints ``str(error)`` and exits with status 2; no traceback.
    """


class DegenerateMechanics(SqueezeRollError):
    """A hull too close to degenerate for exact mechanics: its states and the maxima of its jaw
    distance do not alternate (a vertical contact line within the tolerances of models/mechanics.py)."""
