"""The reports stage: HTML reports of a part or a folder of parts, and the paper's figures drawn
from our own code."""
from squeezeroll.reports.report import make_report, ReportConfig
from squeezeroll.reports.batch import run_batch

__all__ = ["make_report", "ReportConfig", "run_batch"]
