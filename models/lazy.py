"""Packages whose public names load on first use (``lazy_exports``).

A stage's ``__init__`` then costs nothing to import: the command line starts without scipy or
Drake, and ``python -m squeezeroll.verify.checker`` imports no numerical library at all.
"""
import importlib
import sys
import types


def lazy_exports(package, where):
    """Make the already-importing ``package`` (its ``__name__``) load each public name of
    ``where`` ({name: defining module}) on first use; returns ``__all__``.  A submodule of the
    same name as a public one (verify/certify.py, ...) never hides it: import such a module
    with ``importlib.import_module`` or ``from package.module import ...``."""

    class Stage(types.ModuleType):
        def __getattr__(self, name):
            if name not in where:
                raise AttributeError(f"module {self.__name__!r} has no attribute {name!r}")
            value = getattr(importlib.import_module(where[name]), name)
            super().__setattr__(name, value)
            return value

        def __setattr__(self, name, value):
            if name in where and isinstance(value, types.ModuleType):
                return  # the import system binding the submodule: the public name keeps its object
            super().__setattr__(name, value)

    sys.modules[package].__class__ = Stage
    return sorted(where)
