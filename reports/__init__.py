"""The reports stage: HTML reports of a part or a folder of parts, and the paper's figures drawn
from our own code.  Names load on first use."""
from squeezeroll.models.lazy import lazy_exports

__all__ = lazy_exports(__name__, {
    "make_report": "squeezeroll.reports.report",
    "run_batch": "squeezeroll.reports.batch",
    "plot_part": "squeezeroll.reports.report_figures", "plot_functions": "squeezeroll.reports.report_figures",
    "plot_plan": "squeezeroll.reports.report_figures", "plot_friction": "squeezeroll.reports.report_figures",
})
