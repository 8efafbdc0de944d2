"""The verification stage: certificates (friction by Drake contact-wrench optimisation, margin,
guaranteed vertex tolerance), the independent checker, and a part's minimum friction.  Names load
on first use, so that ``python -m squeezeroll.verify.checker`` imports nothing but the checker."""
import importlib
import sys
import types

#: Public name -> the module that defines it.
_WHERE = {
    "certify": "squeezeroll.verify.certify", "CertifyConfig": "squeezeroll.verify.certify",
    "Certificate": "squeezeroll.verify.certificate",
    "FrictionOptions": "squeezeroll.verify.contact_wrench",
    "check": "squeezeroll.verify.checker",
    "part_friction": "squeezeroll.verify.part_friction",
    "friction_curve": "squeezeroll.verify.friction_curve",
    "vertex_guarantee": "squeezeroll.verify.vertex_guarantee",
    "FRICTION_OBJECTIVE": "squeezeroll.verify.friction_objective",
}
__all__ = sorted(_WHERE)


class _Stage(types.ModuleType):
    """This package: each public name loads on first use, and a submodule of the same name
    (certify.py, part_friction.py, ...) never hides it (import those with ``from ... import``)."""

    def __getattr__(self, name):
        if name not in _WHERE:
            raise AttributeError(f"module {self.__name__!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(_WHERE[name]), name)
        super().__setattr__(name, value)
        return value

    def __setattr__(self, name, value):
        if name in _WHERE and isinstance(value, types.ModuleType):
            return  # the import system binding the submodule: the public name keeps its object
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Stage
