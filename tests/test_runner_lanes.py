"""Stages computing side by side (``runner.run.STAGE_LANES``, with more than one job) give the
numbers of the stages computed one after another.

On the Table-2 chain the dynamics, sensitivity and sweep stages read only the excitation: with two
jobs the sensitivity stage starts while the dynamics stage computes (the loaded contact analysis
beside the excitation and dynamics does the same on the default design).
"""
import pytest

from chains import TABLE2_SHORT, chain_summaries
from report import report_stage

from conftest import write_variant


def test_stages_side_by_side_give_the_sequential_numbers(tmp_path):
    path = write_variant(tmp_path, TABLE2_SHORT)
    one, _ = chain_summaries(path, tmp_path / "one-job")
    reports = []
    two, statuses = chain_summaries(path, tmp_path / "two-jobs", jobs=2, reports=reports)
    assert set(statuses.values()) == {"computed"}
    beside = {r.name: r.beside for r in reports}
    assert beside["sensitivity"] == ["dynamics"]          # it started while the dynamics computed
    assert not beside["excitation"] and not beside["report"]
    assert two == one                                     # bit for bit: the stages are pure functions


def test_a_stage_failing_in_a_lane_raises_its_own_error(tmp_path, monkeypatch):
    """The report stage computes last, alone in its lane: its error reaches the caller (it was lost
    once the loop ended, and the run died on a KeyError for the stage's missing report)."""
    def fails(design, inputs, ctx):
        raise RuntimeError("the report stage failed")

    monkeypatch.setattr(report_stage, "compute", fails)
    path = write_variant(tmp_path, TABLE2_SHORT)
    with pytest.raises(RuntimeError, match="the report stage failed"):
        chain_summaries(path, tmp_path / "two-jobs", jobs=2)
