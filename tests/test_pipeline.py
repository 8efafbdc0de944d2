"""trajectories/pipeline.py: run_pipeline computes, as typed values, what a report shows, and
writes nothing (the report only renders it: tests/test_report.py).

Truth (docs/conventions.md, worked examples): the trapezoid has four states, X_rev = 26.642223, and
with start any a minimum friction coefficient of 13/9; its shortest plan is the grasp squeeze and
one roll.
"""
import os

import pytest

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.formats.part_files import bundled_part_path
from squeezeroll.trajectories.pipeline import PipelineConfig, run_pipeline
from squeezeroll.verify.certificate import Certificate


def test_the_pipeline_computes_the_worked_example_and_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    steps = []
    res = run_pipeline(bundled_part_path("trapezoid"), PipelineConfig(mu_available=1.5), on_step=steps.append)
    assert os.listdir(tmp_path) == []
    assert steps == ["part", "plan", "friction", "certificate"]  # no simulation asked for
    assert res.mech.num_states == 4 and res.mech.X_rev == pytest.approx(26.642223, abs=1e-6)
    assert res.plan.length == 2 and res.stroke == res.mech.X_rev
    assert res.part_friction.mu_min == pytest.approx(13 / 9, abs=1e-6)
    assert isinstance(res.certificate, Certificate) and res.certified and res.ok and res.simulation is None
    assert res.certificate.plan_path is None  # bound to a plan file only where one is written
    assert res.checked[0] == 0  # the independent checker verifies the certificate
    assert res.certificate.mu_required >= res.part_friction.mu_min - 1e-9
    assert res.at_speed.mu_static == pytest.approx(res.certificate.mu_required_closed_form, rel=1e-9)


def test_a_failed_simulation_is_a_result_not_an_exception(tmp_path):
    def broken(plan, mech, *, meshcat_html, mu=None):
        raise RuntimeError("solver diverged")
    res = run_pipeline(bundled_part_path("trapezoid"), PipelineConfig(mu_available=1.5, simulate=True),
                       replay_html=tmp_path / "sim" / "replay.html", simulate=broken)
    assert res.certified and not res.ok
    assert res.simulation.error == "RuntimeError: solver diverged" and res.simulation.html is None


def test_the_pipeline_refuses_bad_options():
    with pytest.raises(SqueezeRollError, match=r"run_pipeline: simulate needs replay_html"):
        run_pipeline(bundled_part_path("trapezoid"), PipelineConfig(simulate=True))
    with pytest.raises(SqueezeRollError, match=r"PipelineConfig: 'objective' must be one of margin, friction"):
        PipelineConfig(objective="speed")
