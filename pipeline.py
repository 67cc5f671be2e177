#!/usr/bin/env python3
"""Run the gear-pair pipeline: design -> geometry -> FE stiffness -> excitation -> dynamics.

Examples
--------
python pipeline.py                          # everything, default design designs/paper.toml
python pipeline.py --stage tca              # up to the tooth contact analysis
python pipeline.py --design designs/p1.toml --dry-run
python pipeline.py --force stiffness --jobs 2
"""
from __future__ import annotations

import argparse
import importlib
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT))

from design import DesignError, load_design  # noqa: E402
from runner import registry  # noqa: E402
from runner.cache import Cache  # noqa: E402
from runner.errors import StageError  # noqa: E402
from runner.run import dry_run, run  # noqa: E402

EXIT_BAD_INPUT = 2


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--design", default=str(ROOT / "designs" / "paper.toml"), help="design file (TOML)")
    p.add_argument("--stage", help="run up to this stage (and what it needs)")
    p.add_argument("--force", nargs="?", const="all", metavar="STAGE",
                   help="recompute STAGE (or every planned stage) even if cached")
    p.add_argument("--dry-run", action="store_true", help="say what would run and why; compute nothing")
    p.add_argument("--jobs", type=int, default=1, help="worker processes for independent items (FE positions)")
    p.add_argument("--dask-scheduler", metavar="ADDRESS", help="run independent items on this Dask scheduler")
    p.add_argument("--list-stages", action="store_true", help="list the stages and exit")
    p.add_argument("--cache-dir", default=os.environ.get("GEARPAIR_CACHE", str(ROOT / ".cache")))
    p.add_argument("--results-dir", default=str(ROOT / "results"))
    p.add_argument("--quiet", action="store_true", help="no progress output")
    return p.parse_args(argv)


def bad_input(msg: str) -> int:
    print(f"error: {msg}", file=sys.stderr)
    return EXIT_BAD_INPUT


def print_summary(reports, results_root, design, dry=False):
    print(f"\nDesign {design.name} ({design.path}), hash {design.digest()}")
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
    print(f"from cache: {', '.join(cached) or 'nothing'}")
    print(f"results: {Path(results_root) / design.name}")


def main(argv=None) -> int:
    args = parse_args(sys.argv[1:] if argv is None else argv)
    if args.list_stages:
        for st in registry.STAGES:
            print(f"{st.name:<12} {st.doc}")
        return 0
    if args.jobs < 1:
        return bad_input(f"--jobs must be >= 1, got {args.jobs}")
    try:
        design = load_design(args.design)
        stages = registry.plan(design, args.stage)
        if args.force not in (None, "all"):
            registry.get(args.force)
        for st in stages:  # every stage's own input checks, before any work starts
            module = importlib.import_module(st.module)
            if hasattr(module, "preflight"):
                module.preflight(design)
    except DesignError as exc:
        return bad_input(str(exc))
    except registry.UnknownStageError as exc:
        return bad_input(str(exc))
    cache = Cache(args.cache_dir)
    if args.dry_run:
        print_summary(dry_run(design, stages, cache, args.force), args.results_dir, design, dry=True)
        return 0
    try:
        reports = run(design, stages, cache, args.results_dir, jobs=args.jobs, force=args.force,
                      dask_scheduler=args.dask_scheduler, quiet=args.quiet)
    except DesignError as exc:  # a check that needs an upstream result (e.g. the FE stiffness)
        return bad_input(f"{exc}\n(stages before this one completed and are cached; nothing of "
                         "the failing stage was written)")
    except StageError as exc:
        print(f"error: {exc}\n(stages before this one completed and are cached; nothing of the "
              "failing stage was written)", file=sys.stderr)
        return 1
    print_summary(reports, args.results_dir, design)
    return 0


if __name__ == "__main__":
    sys.exit(main())
