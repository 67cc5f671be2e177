"""The real stages through the CLI: a second run recomputes nothing, a dynamics edit reruns
only what follows the excitation, and --dry-run names the edited field.

The design takes its stiffness from the paper's Table 2 (no FE), so this stays fast; the FE
path is covered by test_end_to_end.py.
"""
import json
import subprocess
import sys

import pytest

from conftest import ROOT


def run_cli(*args, tmp):
    env_args = ["--cache-dir", str(tmp / "cache"), "--results-dir", str(tmp / "results"), "--quiet"]
    proc = subprocess.run([sys.executable, str(ROOT / "pipeline.py"), *args, *env_args],
                          capture_output=True, text=True, cwd=tmp, timeout=900)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc.stdout


def statuses(stdout):
    """stage -> status from the run summary table."""
    out = {}
    for line in stdout.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[1] in ("computed", "cached", "would"):
            out[parts[0]] = parts[1]
    return out


@pytest.fixture(scope="module")
def short_design(tmp_path_factory):
    """The paper design with short simulations, so that a full run takes seconds."""
    from conftest import PAPER, edit_toml
    tmp = tmp_path_factory.mktemp("pipe")
    text = PAPER.read_text().replace('name = "paper"', 'name = "short"', 1)
    text = edit_toml(text, "excitation", "stiffness_source", '"paper-table2"')
    text = edit_toml(text, "dynamics", "duration_s", "0.03")
    text = edit_toml(text, "dynamics", "steady_state_start_s", "0.01")
    path = tmp / "short.toml"
    path.write_text(text)
    return tmp, path


def test_second_run_recomputes_nothing(short_design):
    tmp, path = short_design
    first = statuses(run_cli("--design", str(path), tmp=tmp))
    assert set(first) == {"excitation", "dynamics", "sensitivity", "report"}
    assert set(first.values()) == {"computed"}
    out = run_cli("--design", str(path), tmp=tmp)
    assert set(statuses(out).values()) == {"cached"}
    assert "nothing (all from cache)" in out
    report = (tmp / "results" / "short" / "report.md").read_text()
    assert "Dynamic response" in report and "x rms" in report


def test_dynamics_edit_reruns_only_downstream(short_design):
    tmp, path = short_design
    run_cli("--design", str(path), tmp=tmp)
    from conftest import edit_toml
    path.write_text(edit_toml(path.read_text(), "dynamics", "damping_ratio", "0.06"))
    dry = run_cli("--design", str(path), "--dry-run", tmp=tmp)
    assert "damping_ratio" in dry
    st = statuses(run_cli("--design", str(path), tmp=tmp))
    assert st["excitation"] == "cached"
    assert st["dynamics"] == st["sensitivity"] == st["report"] == "computed"
    summary = json.loads((tmp / "results" / "short" / "dynamics" / "summary.json").read_text())
    assert summary["damping_ratio"] == pytest.approx(0.06)
