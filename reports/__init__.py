"""The reports stage: HTML reports of a part or a folder of parts, and the paper's figures drawn
from our own code.  Names load on first use."""
from squeezeroll.models.lazy import lazy_exports

__all__ = lazy_exports(__name__, {
    "make_report": "squeezeroll.reports.report",
    "run_batch": "squeezeroll.reports.batch",
})
