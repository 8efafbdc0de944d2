"""The project's one error type, for every bad input a user can give."""


class SqueezeRollError(ValueError):
    """A user-facing error: one line, the file first, then what was wanted and what was given.

    The command line prints ``str(error)`` and exits with status 2; no traceback.
    """
