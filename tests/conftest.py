"""Shared fixtures: the default design's text, and a way to write a variant of it."""
import functools
import os
import subprocess
import sys
from pathlib import Path

# One BLAS thread in tests: the machines are small and shared, and the fast tier runs a worker per
# core (a BLAS of two threads per worker on two busy cores made dense solves 25 times slower).
# Set before anything imports numpy: its BLAS reads these once, when it loads.
SINGLE_THREAD = ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS")
for _k in SINGLE_THREAD:
    os.environ.setdefault(_k, "1")

import pytest  # noqa: E402

from design.toml_edit import edit_toml  # noqa: E402,F401  (the tests' variant writer)
from geometry.circular_arc import interference  # noqa: E402
from runner import cache as runner_cache, sources  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "designs" / "paper.toml"


def write_variant(folder, changes=None, name="variant", text=None):
    """Write ``folder/<name>.toml``: the default design (or ``text``) renamed ``name``, with
    ``{(table, key): value_text_or_None}`` applied; returns its path."""
    text = PAPER.read_text() if text is None else text
    text = text.replace('name = "paper"', f'name = "{name}"', 1)
    for (table, key), value in (changes or {}).items():
        text = edit_toml(text, table, key, value)
    path = Path(folder) / f"{name}.toml"
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def gmsh_session():
    """gmsh initialised (quiet) for one test module, finalised after it."""
    gmsh = pytest.importorskip("gmsh")
    gmsh.initialize(["-noenv"], interruptible=False)
    gmsh.option.setNumber("General.Terminal", 0)
    yield gmsh
    gmsh.finalize()


@pytest.fixture
def same_sources(monkeypatch):
    """The project's source hashes read once per module for one test: a test whose sources do
    not change calls the runner many times, and each call parses every stage's imports again."""
    monkeypatch.setattr(runner_cache, "source_hashes", functools.lru_cache(maxsize=None)(sources.source_hashes))


@pytest.fixture
def coarse_interference(monkeypatch):
    """The full-pair interference check at 6 pinion angles per mesh period instead of its 40
    (about 3 s of CPU instead of 20 on the default pair): for tests of what the stages and the
    layout search do with the check's answer. The check itself is tested at 6 angles against the
    HX2 fillet's known interference (test_geometry_interference.py), and at its full resolution
    by every slow-tier chain through the tca stage."""
    monkeypatch.setattr(interference, "pair_clearance",
                        functools.partial(interference.pair_clearance, angles_per_pitch=6))


@pytest.fixture
def design_variant(tmp_path):
    """``design_variant({(table, key): value_text_or_None, ...}, name=...)`` -> path of an edited copy."""
    def make(changes=None, name="variant", text=None):
        return write_variant(tmp_path, changes, name, text)
    return make


def run_pipeline(folder, *args, timeout=1500):
    """``python pipeline.py ARGS`` with its cache and results under ``folder``; asserts exit 0
    and no library warning shown, and returns the printed run summary."""
    cmd = [sys.executable, str(ROOT / "pipeline.py"), "--cache-dir", str(Path(folder) / "cache"),
           "--results-dir", str(Path(folder) / "results"), "--quiet", *args]
    Path(folder).mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, **{k: "1" for k in SINGLE_THREAD})
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=folder, timeout=timeout, env=env)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "Warning" not in proc.stderr, proc.stderr  # library warnings go to <cache>/warnings.log
    return proc.stdout


def stage_statuses(stdout):
    """stage -> status ('computed', 'cached', or 'would' in a dry run) from a run summary."""
    return {p[0]: p[1] for p in (ln.split() for ln in stdout.splitlines())
            if len(p) >= 2 and p[1] in ("computed", "cached", "would")}
