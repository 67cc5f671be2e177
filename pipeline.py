#!/usr/bin/env python3
"""Run the gear-pair pipeline: design -> geometry -> FE stiffness -> excitation -> dynamics.

Examples
--------
python pipeline.py                          # everything, default design designs/paper.toml
python pipeline.py --stage tca              # up to the tooth contact analysis
python pipeline.py --design designs/p1.toml --dry-run
python pipeline.py --force stiffness --jobs 2
python pipeline.py --design designs/paper-table2.toml --stage sensitivity
python pipeline.py --set load.torque_pinion_Nm=120 --set dynamics.damping_ratio=0.03
gearpair --help                             # the same command line, once installed (pip install .)
"""
from __future__ import annotations

import argparse
import importlib
import os
import sys
from pathlib import Path

#: One OpenBLAS thread in this process (unless set before): the parallelism is the worker processes
#: and the stages computing side by side. OpenBLAS's threads spin while they wait: beside one other
#: busy process on 2 cores they took the loaded contact analysis's dense solves from 0.2 to 8.7 s
#: (and its contact cells, in the workers, from 8.6 to 13.1 s). Set before numpy loads OpenBLAS.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

ROOT = Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT))

from design.errors import DesignError  # noqa: E402
from design.loader import load_design  # noqa: E402
from design.view import view  # noqa: E402
from runner import registry  # noqa: E402
from runner.cache import Cache  # noqa: E402
from runner.cluster import ClusterError  # noqa: E402
from runner.errors import StageError  # noqa: E402
from runner.run import dry_run, plan_keys, run, to_compute  # noqa: E402
from runner import warnlog  # noqa: E402

EXIT_BAD_INPUT = 2


def home() -> Path:
    """Where results and the cache go by default: the checkout (``python pipeline.py``, or an
    editable install), else the current folder (the ``gearpair`` command of an installed package)."""
    return ROOT if (ROOT / "pyproject.toml").is_file() else Path.cwd()


def shipped_or_given(design: str) -> Path:
    """``--design`` as given, or a shipped design by name (``--design paper-table2``)."""
    given = Path(design)
    shipped = ROOT / "designs" / (given.name if given.suffix == ".toml" else f"{given.name}.toml")
    return shipped if not given.is_file() and given.parent == Path(".") and shipped.is_file() else given


def parse_args(argv):
    p = argparse.ArgumentParser(prog="gearpair" if Path(sys.argv[0]).name == "gearpair" else None,
                                description=__doc__.split("\n")[0], epilog=__doc__.split("\n\n", 1)[1],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--design", default=str(ROOT / "designs" / "paper.toml"),
                   help="design file (TOML), or the name of a shipped design (paper, paper-table2, p1, hx1); "
                        "a variant may say extends = \"paper.toml\" and list only what it changes")
    p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE", dest="overrides",
                   help="change one design value for this run (repeatable), checked like the file; the "
                        "results go to <design>-set-<hash>/ unless --set design.name=NAME")
    p.add_argument("--stage", help="run up to this stage (and what it needs)")
    p.add_argument("--force", nargs="?", const="all", metavar="STAGE",
                   help="recompute STAGE (or every planned stage) even if cached")
    p.add_argument("--dry-run", action="store_true", help="say what would run and why; compute nothing")
    p.add_argument("--jobs", type=int, default=None,
                   help="worker processes for independent items (FE bodies and positions); default: the cores "
                        "this process may use; 1 runs them in this process")
    p.add_argument("--dask-scheduler", metavar="ADDRESS",
                   help="run independent items on this Dask scheduler (docs/cluster.md)")
    p.add_argument("--dask-wait", type=float, default=60.0, metavar="SECONDS",
                   help="how long to wait for the first Dask worker (default 60)")
    p.add_argument("--list-stages", action="store_true", help="list the stages and exit")
    p.add_argument("--cache-dir", default=os.environ.get("GEARPAIR_CACHE", str(home() / ".cache")))
    p.add_argument("--results-dir", default=str(home() / "results"))
    p.add_argument("--quiet", action="store_true", help="no progress output")
    return p.parse_args(argv)


def bad_input(msg: str) -> int:
    print(f"error: {msg}", file=sys.stderr)
    return EXIT_BAD_INPUT


def available_cores() -> int:
    """The cores this process may run on (its CPU affinity, which a container or ``taskset`` narrows)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not on Linux
        return os.cpu_count() or 1


def print_summary(reports, results_root, design, dry=False, workers=None):
    given = f"; --set {' '.join(design.overrides)}" if design.overrides else ""
    print(f"\nDesign {design.name} ({design.path}{given}), hash {design.digest()}")
    print(f"{'stage':<12} {'status':<10} {'time':>8}  {'items':<15} details")
    for r in reports:
        items = f"{r.items_computed} new/{r.items_cached} cached" if (r.items_computed or r.items_cached) else ""
        t = "" if dry else f"{r.seconds:7.1f}s"
        print(f"{r.name:<12} {r.status:<10} {t:>8}  {items:<15} {'; '.join(r.reasons)}")
    computed = [r.name for r in reports if r.status == "computed"]
    cached = [r.name for r in reports if r.status == "cached"]
    if dry:
        print(f"would run: {', '.join(r.name for r in reports if r.status != 'cached') or 'nothing'}")
        return
    print(f"computed: {', '.join(computed) or 'nothing (all from cache)'}")
    if workers:
        print(f"workers: {workers}")
    beside = [f"{r.name} beside {', '.join(r.beside)}" for r in reports if r.beside]
    if beside:
        print(f"side by side: {'; '.join(beside)}")
    print(f"from cache: {', '.join(cached) or 'nothing'}")
    print(f"results: {Path(results_root) / design.name}")


def main(argv=None) -> int:
    args = parse_args(sys.argv[1:] if argv is None else argv)
    with warnlog.recording() as caught:
        code = _main(args)
    if code != EXIT_BAD_INPUT:  # a refused run writes nothing
        log = warnlog.write_log(caught, Path(args.cache_dir) / "warnings.log")
        if log and code == 0 and not args.quiet:  # a failed run's last line stays its error
            print(f"({len(caught)} library warning{'s' if len(caught) > 1 else ''} written to {log})",
                  file=sys.stderr)
    return code


def _main(args) -> int:
    if args.list_stages:
        for st in registry.STAGES:
            print(f"{st.name:<12} {st.doc}")
        return 0
    jobs = available_cores() if args.jobs is None else args.jobs
    if jobs < 1:
        return bad_input(f"--jobs must be >= 1, got {jobs}")
    if not args.dask_wait > 0:
        return bad_input(f"--dask-wait must be > 0 s, got {args.dask_wait:g}")
    cache = Cache(args.cache_dir)
    try:
        design = load_design(shipped_or_given(args.design), args.overrides)
        stages = registry.plan(design, args.stage)
        if args.force not in (None, "all"):
            registry.get(args.force)
        keys = plan_keys(design, stages, cache)
        # the input checks of every stage that will compute, before any work starts (a cached stage
        # passed them with the same inputs; its module, and the libraries it imports, are not loaded)
        for st in to_compute(stages, keys[0], cache, args.force):
            module = importlib.import_module(st.module)
            if hasattr(module, "preflight"):
                module.preflight(view(design, st))
    except DesignError as exc:
        return bad_input(str(exc))
    except registry.UnknownStageError as exc:
        return bad_input(str(exc))
    if args.dry_run:
        print_summary(dry_run(design, stages, cache, args.force, keys=keys), args.results_dir, design, dry=True)
        return 0
    try:
        reports = run(design, stages, cache, args.results_dir, jobs=jobs, force=args.force,
                      dask_scheduler=args.dask_scheduler, quiet=args.quiet, dask_wait_s=args.dask_wait, keys=keys)
    except ClusterError as exc:
        return bad_input(str(exc))
    except DesignError as exc:  # a check that needs an upstream result (e.g. the FE stiffness)
        return bad_input(f"{exc}\n(stages before this one completed and are cached; nothing of "
                         "the failing stage was written)")
    except StageError as exc:
        print(f"error: {exc}\n(stages before this one completed and are cached; nothing of the "
              "failing stage was written)", file=sys.stderr)
        return 1
    workers = ("none (nothing computed)" if not any(r.status == "computed" for r in reports) else
               f"the Dask cluster at {args.dask_scheduler}" if args.dask_scheduler else
               f"{jobs} processes (--jobs {jobs})" if jobs > 1 else "1 (this process, --jobs 1)")
    print_summary(reports, args.results_dir, design, workers=workers)
    return 0


if __name__ == "__main__":
    sys.exit(main())
