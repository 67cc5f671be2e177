"""The FE positions on a real Dask cluster: `dask scheduler` and `dask worker` started as
processes on 127.0.0.1, from another folder and without PYTHONPATH, as a user starts them.

The cluster's stiffness equals the inline run's (the executor changes where items run, never
what they compute), a worker killed in the middle of an item costs only that item, two runs
of the same stage at once compute it once, and a scheduler that is not there or workers
without the project get one clear line (exit 2) within seconds.
"""
import contextlib
import csv
import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from runner.sources import project_packages

from conftest import ROOT, SINGLE_THREAD, stage_statuses, write_variant

distributed = pytest.importorskip("distributed")

COARSE = {("mesh", "contact_size_factor"): "1.2", ("mesh", "size_max_mm"): "5.0", ("fe", "positions"): "4",
          ("excitation", "stiffness_source"): '"fe"'}
START_TIMEOUT_S = 60   # scheduler and workers up (imports on 2 loaded cores)
RUN_TIMEOUT_S = 300
HIDE_PROJECT = ("# Preload of a worker in an environment without the project: its packages cannot be imported.\n"
                "import sys\n"
                f"for name in {sorted(project_packages())!r}:\n"
                "    sys.modules[name] = None\n")


def user_env() -> dict:
    """The environment of a user's shell: no PYTHONPATH, one BLAS thread per process."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    return dict(env, **{k: "1" for k in SINGLE_THREAD})


def pipeline_cmd(folder, *args):
    return [sys.executable, str(ROOT / "pipeline.py"), "--cache-dir", str(Path(folder) / "cache"),
            "--results-dir", str(Path(folder) / "results"), "--quiet", *args]


def finish(proc, timeout=RUN_TIMEOUT_S):
    out, err = proc.communicate(timeout=timeout)
    return proc.returncode, out, err


def stop(proc) -> None:
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=10)


@contextlib.contextmanager
def processes():
    """A list to append Popen objects to; every one is stopped on exit, also on failure."""
    procs = []
    try:
        yield procs
    finally:
        for p in reversed(procs):
            stop(p)


@contextlib.contextmanager
def dask_cluster(folder, n_workers, preload=None):
    """``(address, worker processes)`` of a scheduler and ``n_workers`` single-thread workers."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    sched_file = folder / "scheduler.json"
    dask = [sys.executable, "-m", "dask"]
    with processes() as procs:
        procs.append(subprocess.Popen(
            dask + ["scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                    "--scheduler-file", str(sched_file), "--idle-timeout", "600"],
            cwd=folder, env=user_env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        t0 = time.monotonic()
        while not sched_file.is_file():
            assert time.monotonic() - t0 < START_TIMEOUT_S and procs[0].poll() is None, "scheduler did not start"
            time.sleep(0.2)
        address = json.loads(sched_file.read_text())["address"]
        workers = []
        for i in range(n_workers):
            extra = ["--preload", str(preload)] if preload else []
            workers.append(subprocess.Popen(
                dask + ["worker", address, "--nthreads", "1", "--nworkers", "1", "--no-nanny", "--no-dashboard",
                        "--host", "127.0.0.1", "--name", f"w{i}", "--local-directory", str(folder / f"w{i}"),
                        "--death-timeout", "30", *extra],
                cwd=folder, env=user_env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
            procs.append(workers[-1])
        if n_workers:
            with distributed.Client(address, timeout=START_TIMEOUT_S, set_as_default=False) as client:
                client.wait_for_workers(n_workers, timeout=START_TIMEOUT_S)
        yield address, workers


def stiffness_rows(folder):
    with open(Path(folder) / "results" / "cluster" / "stiffness" / "stiffness.csv") as fh:
        return [(float(r["phi_rad"]), float(r["K_N_per_m"]), float(r["F_N"])) for r in csv.DictReader(fh)]


def project_importable(folder) -> bool:
    """Whether this Python imports the project from another folder without PYTHONPATH (installed)."""
    probe = subprocess.run([sys.executable, "-c", "import fem.stiffness_stage, runner.context"], cwd=folder,
                           env=user_env(), capture_output=True, timeout=120)
    return probe.returncode == 0


def kill_one_worker_mid_item(address, workers, run, t0) -> None:
    """SIGKILL the first worker once both workers compute an item (the two tooth bodies)."""
    with distributed.Client(address, timeout=START_TIMEOUT_S, set_as_default=False) as watch:
        while len(watch.processing()) < 2 or not all(watch.processing().values()):
            assert run.poll() is None and time.monotonic() - t0 < RUN_TIMEOUT_S, "items never ran on both workers"
            time.sleep(0.1)
    workers[0].send_signal(signal.SIGKILL)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """At once, on 127.0.0.1: two inline runs of the coarse FE stage on one cache, and (when the
    project is installed, so that workers import it) a run on a scheduler and two workers, one
    of them killed in the middle of its item. Together they keep both cores busy."""
    tmp = tmp_path_factory.mktemp("cluster")
    design = write_variant(tmp, COARSE, name="cluster")
    installed = project_importable(tmp)
    with processes() as procs, contextlib.ExitStack() as stack:
        if installed:
            address, workers = stack.enter_context(dask_cluster(tmp / "dask", 2))
        t0 = time.monotonic()
        for run in ("first", "second"):
            cmd = pipeline_cmd(tmp / run, "--design", str(design), "--stage", "stiffness")
            cmd[cmd.index("--cache-dir") + 1] = str(tmp / "cache")
            procs.append(subprocess.Popen(cmd, cwd=tmp, env=user_env(), stdout=subprocess.PIPE,
                                          stderr=subprocess.PIPE, text=True))
        if installed:
            procs.append(subprocess.Popen(
                pipeline_cmd(tmp / "on_cluster", "--design", str(design), "--stage", "stiffness",
                             "--dask-scheduler", address),
                cwd=tmp, env=user_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True))
            kill_one_worker_mid_item(address, workers, procs[-1], t0)
        outs = [finish(p) for p in procs]
        seconds = time.monotonic() - t0
    for code, out, err in outs:
        assert code == 0, out + err
    return dict(tmp=tmp, inline=outs[:2], cluster=outs[2] if installed else None, seconds=seconds)


@pytest.mark.slow
def test_two_concurrent_runs_compute_the_fe_once(runs):
    statuses = [stage_statuses(out) for _, out, _ in runs["inline"]]
    assert sorted(s["stiffness"] for s in statuses) == ["cached", "computed"]
    assert sorted(s["tca"] for s in statuses) == ["cached", "computed"]
    computed = next(out for (_, out, _), s in zip(runs["inline"], statuses) if s["stiffness"] == "computed")
    assert "8 new/0 cached" in computed  # 2 bodies, 4 positions, 2 field sets
    assert not list((runs["tmp"] / "cache").rglob("*.lock"))
    for _, _, err in runs["inline"]:
        assert "Warning" not in err, err


@pytest.mark.slow
def test_positions_on_a_real_dask_cluster_match_inline_with_a_worker_killed(runs):
    if runs["cluster"] is None:
        pytest.skip("the project is not installed in this Python (the README's commands install it with "
                    "requirements.txt's `-e .`); Dask workers could not import it")
    _, out, err = runs["cluster"]
    assert "stiffness    computed" in out and "8 new/0 cached" in out
    on_cluster, inline_rows = stiffness_rows(runs["tmp"] / "on_cluster"), stiffness_rows(runs["tmp"] / "first")
    assert len(on_cluster) == 4 and sum(k > 0 for _, k, _ in on_cluster) >= 2
    flat = lambda rows: [v for row in rows for v in row]
    # The coarse mesh's run-to-run scatter: 2.5e-6 and 1.7e-5 seen on HX2, 7.6e-6 between two inline
    # runs, 1.3e-4 at the 160 deg layout's edge-contact end position (its active set); the default
    # mesh's 32 positions on a cluster are bit-identical to the inline reference
    assert flat(on_cluster) == pytest.approx(flat(inline_rows), rel=5e-4)
    assert "Traceback" not in err and "Warning" not in err, err
    print(f"cluster run: 4 positions, {runs['seconds']:.1f} s with one worker killed, beside two inline runs")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def refused(folder, design, address, wait_s=600):
    """Run against ``address``; returns the one line it printed. With the default ``wait_s`` a run
    that waited for its --dask-wait instead of refusing at once outlives the subprocess timeout
    and fails (no wall-clock bound asserted: the machines are shared)."""
    proc = subprocess.run(pipeline_cmd(folder, "--design", str(design), "--stage", "stiffness",
                                       "--dask-scheduler", address, "--dask-wait", str(wait_s)),
                          cwd=folder.parent, env=user_env(), capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert not (folder / "results").exists()
    return proc.stderr


def test_an_unreachable_scheduler_is_one_clear_line(tmp_path):
    design = write_variant(tmp_path, COARSE, name="cluster")
    err = refused(tmp_path / "run", design, f"tcp://127.0.0.1:{free_port()}")
    assert "cannot reach a Dask scheduler" in err and "dask scheduler" in err and "docs/cluster.md" in err


@pytest.mark.slow   # a real Dask cluster (the unreachable-scheduler line stays in the fast tier)
def test_workers_without_the_project_are_one_clear_line(tmp_path):
    design = write_variant(tmp_path, COARSE, name="cluster")
    preload = tmp_path / "hide_project.py"
    preload.write_text(HIDE_PROJECT)
    with dask_cluster(tmp_path / "dask", 1, preload=preload) as (address, _):
        err = refused(tmp_path / "run", design, address)
    assert "cannot import the project" in err and "install the project in the workers' environment" in err


@pytest.mark.slow   # a real Dask cluster (the unreachable-scheduler line stays in the fast tier)
def test_a_scheduler_without_workers_is_one_clear_line(tmp_path):
    design = write_variant(tmp_path, COARSE, name="cluster")
    with dask_cluster(tmp_path / "dask", 0) as (address, _):
        err = refused(tmp_path / "run", design, address, wait_s=1)
    assert "no Dask worker connected" in err and f"dask worker {address}" in err and "--dask-wait" in err
