"""The small designs the fast tests share, and two ways to run a chain without starting Python.

``TABLE2_SHORT`` and ``FE_COARSE`` are edits of the default design (``conftest.write_variant``):
the fast tier runs these, the converged designs run in the slow tier (tests/README.md).

* :func:`run_cli` is ``python pipeline.py ARGS`` in this process: the same ``pipeline.main``, the
  same exit code and printed summary, without an interpreter start and the imports of every stage
  (about 3 s of CPU each on this machine).
* :func:`chain_summaries` loads or computes each stage through the runner into a cache, as a run
  does, and returns each stage's ``summary()`` without writing the results folders (most of a
  Table-2 chain's CPU time is drawing its 24 figures).
"""
import importlib
import io
import json
import tempfile
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pipeline
from design.loader import load_design
from runner import registry
from runner.atomic import write_json
from runner.cache import Cache
from runner.run import run

#: The paper pair on its Table 2 stiffness (no geometry, no FE) with short simulations and few
#: speeds of short runs: excitation -> dynamics -> sensitivity -> sweep -> report in about a second of
#: CPU without the figures (chain_summaries), 12-15 s with them (run_cli).
TABLE2_SHORT = {("excitation", "stiffness_source"): '"paper-table2"', ("dynamics", "duration_s"): "0.03",
                ("dynamics", "steady_state_start_s"): "0.01", ("sweep", "speeds"): "12",
                ("sweep", "regime_speeds"): "4", ("sweep", "settle_mesh_periods"): "30",
                ("sweep", "record_mesh_periods"): "20", ("sensitivity", "factors"): "[0.8, 1.0, 1.2]"}

#: The paper pair on its FE stiffness, on the coarsest mesh the fast tier uses: h = 3 Hertz b on the
#: path, 6 mm far field, 3 positions over 100 deg, short simulations. Its numbers are far from the
#: converged ones (docs/fem.md); the tests on it check identities that hold on any mesh.
FE_COARSE = {("excitation", "stiffness_source"): '"fe"', ("mesh", "contact_size_factor"): "3.0",
             ("mesh", "size_max_mm"): "6.0", ("fe", "positions"): "3", ("fe", "engagement_deg"): "100.0",
             ("dynamics", "duration_s"): "0.03", ("dynamics", "steady_state_start_s"): "0.01",
             ("sweep", "speeds"): "30", ("sweep", "regime_speeds"): "6"}


def cli_args(folder, *args) -> list:
    """The command line of a run whose cache and results are under ``folder``."""
    return ["--cache-dir", str(Path(folder) / "cache"), "--results-dir", str(Path(folder) / "results"),
            "--quiet", *map(str, args)]


def run_cli(folder, *args) -> str:
    """``python pipeline.py ARGS`` in this process, cache and results under ``folder``; asserts
    exit 0 and no library warning shown, and returns the printed run summary."""
    Path(folder).mkdir(parents=True, exist_ok=True)
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = pipeline.main(cli_args(folder, *args))
    assert code == 0, out.getvalue() + err.getvalue()
    assert "Warning" not in err.getvalue(), err.getvalue()  # library warnings go to <cache>/warnings.log
    return out.getvalue()


def chain_summaries(design_path, cache_dir, target=None, jobs=1, reports=None) -> tuple[dict, dict]:
    """``({stage: summary}, {stage: "computed" or "cached"})`` of the stages a run of
    ``design_path`` (up to ``target``) plans, each loaded from ``cache_dir`` or computed into it by
    the runner (``jobs`` as ``--jobs``); no results folder is written. The summaries go through JSON
    as ``summary.json`` does (tuples become lists). ``reports``: a list that receives the runner's
    stage reports."""
    design = load_design(design_path)
    stages = registry.plan(design, target)
    cache = Cache(cache_dir)
    summaries, statuses = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        scratch = Path(tmp) / "summary.json"
        done = run(design, stages, cache, None, jobs=jobs, quiet=True)
        if reports is not None:
            reports.extend(done)
        for st, rep in zip(stages, done):
            write_json(scratch, importlib.import_module(st.module).summary(cache.load(st.name, rep.key)))
            summaries[st.name], statuses[st.name] = json.loads(scratch.read_text()), rep.status
    return summaries, statuses
