"""Every example is also a test: it must run, and print the numbers its docstring promises."""
import re
import subprocess
import sys

import pytest

from conftest import ROOT

EXAMPLES = sorted((ROOT / "examples").glob("*.py"))


def run_example(path):
    proc = subprocess.run([sys.executable, str(path)], capture_output=True, text=True, timeout=600,
                          cwd=ROOT, env={"PYTHONPATH": str(ROOT), "OMP_NUM_THREADS": "1",
                                         "MKL_NUM_THREADS": "1", "PATH": "/usr/bin:/bin"})
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_example_runs(path):
    assert run_example(path).strip()


def test_paper_dynamics_example_reproduces_the_paper():
    out = run_example(ROOT / "examples" / "paper_dynamics.py")
    line = next(ln for ln in out.splitlines() if ln.startswith("paper-reporting"))
    x_mm, F_N = map(float, re.findall(r"= ([0-9.e+-]+)", line)[:2])
    assert x_mm == pytest.approx(0.11989, rel=5e-3)      # paper Section 4.3
    assert F_N == pytest.approx(1.3091e5, rel=5e-3)


def test_contact_analysis_example_matches_the_paper_engagement():
    out = run_example(ROOT / "examples" / "contact_analysis.py")
    window = float(re.search(r"\(([0-9.]+) deg\)", out).group(1))
    ratio = float(re.search(r"contact ratio ([0-9.]+)", out).group(1))
    assert ratio == pytest.approx(window / 40.0, rel=1e-3)   # contact ratio = window / tooth pitch (z1 = 9)
    assert 90.0 < window < 165.0                            # paper: 160 deg counting the face widths only
