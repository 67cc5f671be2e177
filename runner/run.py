"""Run the planned stages: load what the cache has, compute the rest, write results."""
from __future__ import annotations

import importlib
import json
import sys
import time
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path

from design.view import view

from . import atomic, cache as cache_mod, sources
from .context import StageContext, make_executor, close_executor
from .warmup import Warmup


@dataclass
class StageReport:
    name: str
    key: str
    status: str            # "computed", "cached", or "would run" / "cached" in a dry run
    reasons: list = field(default_factory=list)
    seconds: float = 0.0
    items_computed: int = 0
    items_cached: int = 0
    results_dir: str = ""
    beside: list = field(default_factory=list)   # the stages computing in the other lanes at its start


#: stages computing side by side at most (with more than one job): two lanes fill a 2-core machine
#: while one stage waits on a single worker process (the loaded contact analysis's coupling body)
STAGE_LANES = 2

#: the source index (runner/sources.py) in the cache folder: file hashes and imports by (mtime, size)
SOURCE_INDEX = "sources-index.json"
#: the libraries' versions (runner/cache.py), valid while the import path's folders are unchanged
LIBRARY_VERSIONS = "library-versions.json"


def plan_keys(design, stages, cache):
    """Manifest and key of each planned stage (keys chain through upstream keys)."""
    sources.load_index(cache.root / SOURCE_INDEX)
    cache_mod.load_versions(cache.root / LIBRARY_VERSIONS)
    keys, mans = {}, {}
    for st in stages:
        man = cache_mod.manifest(st, design, {u: keys[u] for u in st.upstream(design)})
        mans[st.name], keys[st.name] = man, cache_mod.key_of(man)
    sources.save_index(cache.root / SOURCE_INDEX)
    cache_mod.save_versions(cache.root / LIBRARY_VERSIONS)
    return keys, mans


def to_compute(stages, keys, cache, force=None) -> list:
    """The planned stages that a run computes: forced, or without a cache entry under their key."""
    return [st for st in stages if force in ("all", st.name) or not cache.has(st.name, keys[st.name])]


def dry_run(design, stages, cache, force=None, keys=None):
    """What a run would do, stage by stage, and why (``keys``: :func:`plan_keys`, if done already)."""
    keys, mans = keys or plan_keys(design, stages, cache)
    out = []
    for st in stages:
        forced = force == "all" or force == st.name
        if cache.has(st.name, keys[st.name]) and not forced:
            out.append(StageReport(st.name, keys[st.name], "cached"))
        else:
            why = ["forced"] if forced else cache_mod.changes(cache.latest(st.name, design.name), mans[st.name])
            out.append(StageReport(st.name, keys[st.name], "would run", why))
    return out


def _results_current(st, design, key, results_root: Path) -> bool:
    stamp = results_root / design.name / st.name / "stage.json"
    try:
        return json.loads(stamp.read_text()).get("key") == key
    except (OSError, ValueError):
        return False


def _write_results(st, module, result, design, key, results_root: Path) -> str:
    final = results_root / design.name / st.name
    tmp = atomic.new_tmp_dir(final)
    module.write(result, tmp, design)
    atomic.write_json(tmp / "stage.json", {"stage": st.name, "key": key, "design": design.name,
                                           "design_hash": design.digest(),
                                           "written": time.strftime("%Y-%m-%dT%H:%M:%S%z")})
    atomic.replace_dir(tmp, final)
    return str(final)


class _Writer:
    """Writes the stages' results folders one after another, in a thread while the next stages
    compute (``background``), or at once. One thread in turn: matplotlib's pyplot is not safe to
    use from two threads at a time, and the report's folder reads the folders written before it.
    An error of a write is raised by :meth:`close`."""

    def __init__(self, background: bool):
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="gearpair-write") if background else None
        self._pending = []

    def submit(self, fn, *args) -> None:
        if self._pool is None:
            fn(*args)
        else:
            self._pending.append(self._pool.submit(fn, *args))

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True)
            for fut in self._pending:
                fut.result()


def _compute_once(st, module, design, inputs, key, man, cache, rep, ctx):
    """Compute and store one stage under its lock; a run that waited for another run's
    lock loads that run's entry instead (``rep`` says which happened)."""
    def waiting(holder):
        if not ctx.quiet:
            print(f"[{st.name}] waiting: run {holder.get('pid', '?')} on {holder.get('host', '?')} is computing "
                  "the same entry", file=sys.stderr, flush=True)

    with cache.lock(st.name, key, on_wait=waiting):
        if not ctx.force and cache.has(st.name, key):
            rep.status, rep.reasons = "cached", ["computed meanwhile by a concurrent run"]
            return cache.load(st.name, key)
        if not ctx.quiet:
            print(f"[{st.name}] computing: {'; '.join(rep.reasons)}", file=sys.stderr, flush=True)
        result = module.compute(design, inputs, ctx)
        cache.store(st.name, key, result, man, design.name)
    rep.items_computed, rep.items_cached = ctx.items_computed, ctx.items_cached
    return result


def _ready(st, design, finished, planned) -> bool:
    """Every planned upstream stage of ``st`` has finished (loaded or computed)."""
    return all(u in finished for u in st.upstream(design) if u in planned)


def run(design, stages, cache, results_root, jobs=1, force=None, dask_scheduler=None, quiet=False,
        dask_wait_s=60.0, keys=None):
    """Run ``stages`` for ``design``; returns one :class:`StageReport` per stage, in their order.

    A cached stage is loaded (and its module imported) only when a stage after it computes, or
    its results folder was written from another key: a run with nothing to do reads no result.
    With more than one job, up to :data:`STAGE_LANES` stages compute side by side, each as soon as
    the stages it reads have finished (on the default design the loaded contact analysis beside
    the excitation, dynamics and sweep, which read only the FE stiffness), and the folders are
    written in a thread while the next stages compute (:class:`_Writer`); a stage's time in its
    report is then its compute (and load) alone, with the stage beside it sharing the cores.
    ``keys``: :func:`plan_keys`, if done already. ``results_root`` None: every stage is loaded or
    computed into the cache as usual, but no results folder is written (no figures drawn); the
    tests' in-process chains compare stage summaries this way (tests/chains.py).
    """
    keys, mans = keys or plan_keys(design, stages, cache)
    by_name = {st.name: st for st in stages}
    computing = {st.name for st in to_compute(stages, keys, cache, force)}
    results, summaries, reports = {}, {}, {}

    def result_of(name):
        if name not in results:
            results[name] = cache.load(name, keys[name])
        return results[name]

    def summary_of(name):
        if name not in summaries:
            module = importlib.import_module(by_name[name].module)
            summaries[name] = module.summary(result_of(name)) if hasattr(module, "summary") else None
        return summaries[name]

    # the executor (worker processes, or a Dask cluster checked here) only when something computes
    executor = make_executor(jobs, dask_scheduler, [st.module for st in stages], dask_wait_s) if computing else None
    # the warm-ups of the stages that will compute, on a core of this machine (not with --jobs 1)
    warmup = Warmup([st.warm for st in stages if st.name in computing and st.warm] if jobs > 1 else [])
    # the results folders written while the next stages compute (not with --jobs 1); the run ends
    # when the last one is written
    writer = _Writer(background=jobs > 1 and bool(computing))
    lanes = ThreadPoolExecutor(max_workers=STAGE_LANES, thread_name_prefix="gearpair-stage") \
        if jobs > 1 and len(computing) > 1 else None
    running = {}                             # future -> (stage, its view of the design, report, start time)
    failure = None

    def start(st):
        """Compute ``st`` (in a lane, or here), or take it from the cache."""
        rep, t0 = StageReport(st.name, keys[st.name], "cached"), time.perf_counter()
        seen = view(design, st)              # the stage sees only the sections it declares
        if st.name not in computing:
            finish(st, seen, rep, t0)
            return
        forced = force in ("all", st.name)
        module = importlib.import_module(st.module)
        rep.status = "computed"
        rep.reasons = ["forced"] if forced else cache_mod.changes(cache.latest(st.name, design.name), mans[st.name])
        ctx = StageContext(st.name, keys[st.name], cache, executor, jobs, force=forced, quiet=quiet,
                           summaries={u: summary_of(u) for u in st.upstream(design)})
        inputs = {u: result_of(u) for u in st.upstream(design)}

        def compute():
            warmup.wait(st.warm)
            return _compute_once(st, module, seen, inputs, keys[st.name], mans[st.name], cache, rep, ctx)
        if lanes is None:
            results[st.name] = compute()
            finish(st, seen, rep, t0)
        else:
            rep.beside = [s.name for s, *_ in running.values()]
            running[lanes.submit(compute)] = (st, seen, rep, t0)

    def finish(st, seen, rep, t0):
        cache.remember(st.name, mans[st.name], design.name)
        if results_root is not None:
            final = Path(results_root) / design.name / st.name
            if force in ("all", st.name) or not _results_current(st, design, keys[st.name], Path(results_root)):
                writer.submit(_write_results, st, importlib.import_module(st.module), result_of(st.name), seen,
                              keys[st.name], Path(results_root))
            rep.results_dir = str(final)
        rep.seconds = time.perf_counter() - t0
        reports[st.name] = rep

    try:
        waiting = list(stages)                # in the registry's order, which is an order of the DAG
        while waiting or running:
            while failure is None and waiting:
                st = next((s for s in waiting if _ready(s, design, reports, by_name)), None)
                if st is None or (st.name in computing and len(running) >= STAGE_LANES):
                    break
                waiting.remove(st)
                start(st)
            if not running:                   # a stage failed, or none is left to start
                break
            done, _ = wait(running, return_when=FIRST_COMPLETED)
            for fut in done:
                st, seen, rep, t0 = running.pop(fut)
                try:
                    results[st.name] = fut.result()
                except BaseException as exc:     # the stages running beside it finish first
                    failure = failure or exc
                    continue
                finish(st, seen, rep, t0)
        if failure is not None:
            raise failure
        if waiting:                           # cannot happen with the registry's order
            raise RuntimeError(f"stages {[s.name for s in waiting]} wait for stages that never run")
    finally:
        try:
            if lanes is not None:             # an error or Ctrl-C: the stages running finish first
                lanes.shutdown(wait=True)
            writer.close()
        finally:
            warmup.close()
            close_executor(executor)
    return [reports[st.name] for st in stages]
