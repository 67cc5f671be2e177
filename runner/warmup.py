"""Warm-up of the stages that will compute, in a background process while earlier stages run.

A stage may name a warm-up module (``Stage.warm`` in runner/registry.py) whose ``warm()`` does
work that lands on disk and that the stage's compute would otherwise do first (numba's compiled
kernels: dynamics/warmup.py). A cold run starts one process for all of them at its start (the tca
stage leaves the second core idle) and waits for it before the first such stage computes;
whatever the process did not finish, the stage does itself.
"""
from __future__ import annotations

import importlib
import multiprocessing
import os
import threading

from .context import SINGLE_THREAD_ENV


def _run(modules, env) -> None:
    os.environ.update(env)
    for name in modules:
        importlib.import_module(name).warm()


class Warmup:
    """The background process running ``warm()`` of each module in ``modules`` (none: no process)."""

    def __init__(self, modules):
        self.modules = sorted(set(modules))
        self._proc = None
        self._lock = threading.Lock()         # stages computing side by side may wait at once
        if self.modules:
            self._proc = multiprocessing.get_context("spawn").Process(
                target=_run, args=(self.modules, SINGLE_THREAD_ENV), daemon=True, name="gearpair-warmup")
            self._proc.start()

    def wait(self, module: str) -> None:
        """Before a stage with warm-up ``module`` computes: let the warm-up finish."""
        with self._lock:
            if self._proc is not None and module in self.modules:
                self._proc.join()
                self._proc = None

    def close(self) -> None:
        """End the warm-up (a run that stopped early does not wait for it; what it wrote is whole:
        numba writes its cache files under temporary names)."""
        with self._lock:
            if self._proc is not None:
                self._proc.terminate()
                self._proc.join()
                self._proc = None
