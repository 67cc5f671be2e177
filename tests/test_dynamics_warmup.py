"""The background warm-up (dynamics/warmup.py) covers every kernel specialisation that the dynamics,
sensitivity and sweep stages call: after ``warm()`` in one process, a second process running the
three stages on an empty numba cache otherwise (the warm-up's only) compiles nothing, and the time
response and the sweep's runs share one specialisation of the integration loop.

Slow tier: the warm-up compiles every kernel from nothing (about 30 CPU s), as in a fresh clone.
"""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from chains import TABLE2_SHORT
from conftest import write_variant

ROOT = Path(__file__).resolve().parent.parent

#: the stages through the runner in this process, then each kernel dispatcher's cache misses
#: (a miss: a specialisation compiled here, not loaded from the warm-up's cache)
STAGES_THEN_MISSES = """
import json, sys
sys.path.insert(0, {tests!r})
from chains import chain_summaries
from dynamics import rk4_kernel
from dynamics.multi_dof import kernel as multi_dof_kernel
chain_summaries({design!r}, {cache!r}, "report")
kernels = {{"rk4_kernel.integrate": rk4_kernel.integrate, "rk4_kernel._split_step": rk4_kernel._split_step,
           "rk4_kernel._rk4_direct": rk4_kernel._rk4_direct, "multi_dof.kernel.integrate": multi_dof_kernel.integrate}}
print(json.dumps({{name: {{"misses": sum(k.stats.cache_misses.values()), "hits": sum(k.stats.cache_hits.values()),
                         "specialisations": len(k.signatures)}} for name, k in kernels.items()}}))
"""


@pytest.mark.slow
def test_the_stages_compile_nothing_after_the_warm_up(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"), OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
    subprocess.run([sys.executable, "-c", "from dynamics.warmup import warm; warm()"], cwd=ROOT, env=env, check=True)
    # the Table-2 chain with the default design's [bearings]: SDOF readings, the multi-DOF model beside
    # them, the sensitivity cases and a sweep (the time step and split flags as the default design's)
    design = write_variant(tmp_path, TABLE2_SHORT, name="warm")
    code = STAGES_THEN_MISSES.format(tests=str(ROOT / "tests"), design=str(design), cache=str(tmp_path / "cache"))
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, check=True, capture_output=True, text=True)
    stats = json.loads(out.stdout.strip().splitlines()[-1])
    assert {name: s["misses"] for name, s in stats.items()} == {name: 0 for name in stats}, stats
    # the kernels the stages call were loaded from the warm-up's cache (not merely left uncalled)
    for name in ("rk4_kernel.integrate", "multi_dof.kernel.integrate"):
        assert stats[name]["hits"] >= 1, stats
    # the time response and every sweep run share one compiled loop (dynamics.sweep.ensemble.SHARED_ARGUMENTS;
    # the sweep's runs are calls of it from Python threads, dynamics/sweep/ensemble.py)
    assert stats["rk4_kernel.integrate"]["specialisations"] == 1, stats
