"""Run a sweep's chains in rounds, each run cached on its own under a content key.

A run's key is the hash of everything that decides its result: the model at that speed and
torque (every field), the numerics, the source of the integration code, and its start: static
equilibrium, or the key of the run it continues from. Runs from static equilibrium therefore
depend on nothing but their own speed, so a widened or refined range reuses every speed already
computed; a continuation chain reuses the prefix of runs whose predecessors are unchanged.

The chains run in ``rounds`` ensemble calls (each advances every continuation chain by a slice
and takes a share of the single runs), so a progress bar moves and an interrupted sweep resumes.
"""
from __future__ import annotations

import hashlib
import json
import math
import pickle
from dataclasses import asdict

import numba
import numpy as np

from runner import atomic
from runner.sources import source_hashes

from dynamics.sweep import speed_sweep as SW
from dynamics.sweep import ensemble as K

EQUILIBRIUM = "static-equilibrium"


def run_keys(models, chains, numerics: SW.Numerics) -> list:
    """Content key of every run (index = run), chained along the chains."""
    code = source_hashes("dynamics.sweep.speed_sweep")  # the run: speed_sweep and the kernels it imports
    base = {"code": code, "numerics": asdict(numerics)}
    keys = [None] * len(models)
    for chain in chains:
        prev = EQUILIBRIUM
        for r in chain:
            text = json.dumps({**base, "model": asdict(models[r]), "start": prev}, sort_keys=True)
            keys[r] = prev = hashlib.sha256(text.encode()).hexdigest()[:32]
    return keys


class RunStore:
    """Run results by key under the stage's cache folder (``<cache>/sweep/runs.items/``); a None
    cache stores nothing.

    The runs of one round are stored together, in one file named by the hash of their keys
    (:meth:`put_many`): one atomic write (with its fsync) per round instead of one per run, 20
    files for a sweep instead of 1800. Every stored file is read at the first look-up; a run
    stored on its own, by an earlier version, is still found under its key.
    """

    def __init__(self, cache=None, stage="sweep", force=False):
        self.cache, self.stage, self.force = cache, stage, force
        self._known = None

    def _folder(self):
        return self.cache.item_path(self.stage, "runs", "x").parent

    def _path(self, key):
        return self.cache.item_path(self.stage, "runs", key)

    def _load(self) -> dict:
        if self._known is None:
            self._known = {}
            folder = self._folder()
            for path in sorted(folder.glob("slice-*.pkl")) if folder.is_dir() else ():
                try:
                    self._known.update(atomic.read_pickle(path))
                except (OSError, EOFError, pickle.UnpicklingError):
                    continue                     # an unreadable slice only costs its runs again
        return self._known

    def get(self, key):
        if self.cache is None or self.force:
            return None
        hit = self._load().get(key)
        if hit is None:
            path = self._path(key)
            hit = atomic.read_pickle(path) if path.is_file() else None
        return hit

    def put_many(self, values: dict) -> None:
        """Store ``{key: (stats, poincare)}`` in one file."""
        if self.cache is None or not values:
            return
        name = hashlib.sha256("".join(sorted(values)).encode()).hexdigest()[:32]
        atomic.write_pickle(self._folder() / f"slice-{name}.pkl", values)
        if self._known is not None:
            self._known.update(values)

    def put(self, key, value):
        self.put_many({key: value})


def round_slices(chains, rounds: int, costs, workers: int) -> list:
    """Per round, a list of (chain index, runs of that chain in this round).

    Every continuation chain is cut into ``rounds`` consecutive slices, slice k in round k. The
    single runs are then dealt, costliest first (``costs``: RK4 steps of each run), to the round
    whose time grows least, a round taking max(its costliest piece, its total / ``workers``): a
    round that holds the slow end of a chain (the low speeds, the most steps per run) gets the
    single runs that keep its other workers busy meanwhile, instead of an equal number of runs
    in every round (7 % of the default design's sweep was workers waiting for a round's end).
    """
    out = [[] for _ in range(rounds)]
    total = [0.0] * rounds
    longest = [0.0] * rounds
    singles = []
    for j, chain in enumerate(chains):
        if len(chain) == 1:
            singles.append(j)
            continue
        size = math.ceil(len(chain) / rounds)
        for k in range(0, len(chain), size):
            seg = chain[k:k + size]
            cost = float(sum(costs[r] for r in seg))
            out[k // size].append((j, seg))
            total[k // size] += cost
            longest[k // size] = max(longest[k // size], cost)

    def span(i, extra=0.0):
        return max(longest[i], extra, (total[i] + extra) / workers)

    for j in sorted(singles, key=lambda j: -float(costs[chains[j][0]])):
        cost = float(costs[chains[j][0]])
        i = min(range(rounds), key=lambda i: (span(i, cost) - span(i), total[i]))
        out[i].append((j, chains[j]))
        total[i] += cost
        longest[i] = max(longest[i], cost)
    return [r for r in out if r]


def run_all(models, chains, numerics: SW.Numerics, store: RunStore | None = None, progress=None, rounds=20):
    """Integrate every run (cached runs are loaded); returns (stats, poincare_x_m, n_computed, n_cached).

    ``progress(n)`` is called with the number of runs finished after each round.
    """
    store = store or RunStore()
    keys = run_keys(models, chains, numerics)
    n = len(models)
    stats = np.zeros((n, K.N_STAT))
    poinc = np.zeros((n, numerics.record_mesh_periods + 1))
    planned, duplicate = {}, {}                  # key -> run computing it; run -> run holding its result
    todo, starts = [], []
    for chain in chains:
        start, i = None, 0
        while i < len(chain) and (hit := store.get(keys[chain[i]])) is not None:
            stats[chain[i]], poinc[chain[i]] = hit
            start = (hit[0][K.S_X_END], hit[0][K.S_V_END])
            i += 1
        if i == len(chain):
            continue
        if len(chain) == 1 and keys[chain[0]] in planned:
            duplicate[chain[0]] = planned[keys[chain[0]]]     # the same run from equilibrium, planned already
            continue
        for r in chain[i:]:
            planned.setdefault(keys[r], r)
        todo.append(chain[i:])
        starts.append(start)
    n_computed = sum(len(c) for c in todo)
    if progress:
        progress(n - n_computed)
    costs = SW.run_steps(models, numerics)
    for part in round_slices(todo, max(1, min(rounds, max((len(c) for c in todo), default=1))), costs,
                             numba.get_num_threads()):
        runs = [r for _j, seg in part for r in seg]
        local = {r: i for i, r in enumerate(runs)}
        st, pc = SW.integrate([models[r] for r in runs], [[local[r] for r in seg] for _j, seg in part],
                              [starts[j] for j, _seg in part], numerics)
        for r, i in local.items():
            stats[r], poinc[r] = st[i], pc[i]
        store.put_many({keys[r]: (st[i].copy(), pc[i].copy()) for r, i in local.items()})
        for j, seg in part:                      # the next slice of a chain continues from here
            starts[j] = (stats[seg[-1], K.S_X_END], stats[seg[-1], K.S_V_END])
        if progress:
            progress(len(runs))
    for r, src in duplicate.items():
        stats[r], poinc[r] = stats[src], poinc[src]
    return stats, poinc, n_computed, n - n_computed
