"""The FE positions on a local Dask cluster (``--dask-scheduler``) give the same stiffness as the
same positions run inline: the executor changes where items run, never what they compute."""
import csv
import os
import subprocess
import sys

import pytest

from conftest import PAPER, ROOT, edit_toml

COARSE = {("mesh", "contact_size_factor"): "1.2", ("mesh", "size_max_mm"): "5.0", ("fe", "positions"): "4",
          ("excitation", "stiffness_source"): '"fe"'}


def stiffness_csv(root):
    with open(root / "results" / "dask" / "stiffness" / "stiffness.csv") as fh:
        return [(float(r["phi_rad"]), float(r["K_N_per_m"])) for r in csv.DictReader(fh)]


@pytest.mark.slow
def test_positions_on_a_local_dask_cluster_match_inline(tmp_path):
    distributed = pytest.importorskip("distributed")
    text = PAPER.read_text().replace('name = "paper"', 'name = "dask"', 1)
    for (table, key), value in COARSE.items():
        text = edit_toml(text, table, key, value)
    design = tmp_path / "dask.toml"
    design.write_text(text)
    env = dict(os.environ, OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")

    def run(where, *extra):
        proc = subprocess.run([sys.executable, str(ROOT / "pipeline.py"), "--design", str(design), "--stage",
                               "stiffness", "--quiet", "--cache-dir", str(where / "cache"),
                               "--results-dir", str(where / "results"), *extra],
                              capture_output=True, text=True, timeout=900, env=env, cwd=tmp_path)
        assert proc.returncode == 0, proc.stdout + proc.stderr
        return proc.stdout

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        out = run(tmp_path / "on_dask", "--dask-scheduler", cluster.scheduler_address)
    assert "stiffness    computed" in out
    run(tmp_path / "inline")
    on_dask, inline = stiffness_csv(tmp_path / "on_dask"), stiffness_csv(tmp_path / "inline")
    assert len(on_dask) == 4
    assert [v for row in on_dask for v in row] == pytest.approx([v for row in inline for v in row], rel=1e-4)  # round-off: 6e-6 seen
    assert sum(k > 0 for _, k in on_dask) >= 2
