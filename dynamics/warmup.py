"""Compile the numba kernels of the dynamics, sensitivity and sweep stages ahead of their use.

numba keeps what it compiles on disk (``cache=True``, beside the sources), so a process that
runs :func:`warm` once leaves every later process a cache to load (0.3 s) instead of a compile
(about 21 CPU s in a fresh clone, bench/bench_pipeline.py's first line; some 10 of them the
multi-DOF kernel's). The runner calls it in a background process while the stages before these
compute (``runner.warmup``); the kernels are called with the argument types the stages use, on
models integrated over a millisecond.

Covered: the SDOF time response (dynamics and sensitivity stages), the SDOF sweep's ensemble
(sweep stage) and the multi-DOF time response (the dynamics stage of every design with
[bearings], the default design included; a design without them compiles it for nothing, on the
core the tca stage leaves idle). Not covered: the multi-DOF sweep's ensemble, which only a design
with [dynamics] model = "multi-dof" runs; compiling it here would cost every other design the
CPU of that compile, taken from the stages before.
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from design.loader import load_design
from dynamics import design_model as dm
from dynamics import readings as R
from dynamics import rk4
from dynamics.multi_dof import design_model as mdm
from dynamics.multi_dof import response as multi_dof_response
from dynamics.sweep import speed_sweep as SW
from excitation.mesh_excitation import table2_excitation

#: a shipped design with [bearings] and the paper's Table 2 stiffness (no FE): its multi-DOF model
#: has the argument types of every design's (arrays, and a bool for the constant mesh vector)
MULTI_DOF_DESIGN = Path(__file__).resolve().parent.parent / "designs" / "paper-table2.toml"


def warm() -> None:
    """Compile (or load) every kernel specialisation the stages call (module docstring)."""
    warm_sdof()
    warm_multi_dof()


def warm_sdof() -> None:
    """The time response with and without the split at the backlash, with and without the
    Poincare section, and the sweep's ensemble."""
    case = R.physical(duration_s=1e-3)
    for split in (False, True):
        settings = replace(case.settings, split_at_backlash=split)
        for poincare in (False, True):
            rk4.simulate(case.model, settings, windows=[(0.0, None)], poincare=poincare)
        SW.integrate([case.model], [[0]], [None], SW.Numerics(step_s=case.settings.step_s, settle_mesh_periods=1,
                                                              record_mesh_periods=1, split_at_backlash=split))


def warm_multi_dof() -> None:
    """The multi-DOF time response (``dynamics.multi_dof.response.run``), on the model of
    :data:`MULTI_DOF_DESIGN` at its nominal mesh geometry."""
    design = load_design(MULTI_DOF_DESIGN)
    excitation = table2_excitation(design.gear, design.load, design.excitation, design.dynamics)
    reading = dm.physical_reading(design, excitation)
    model = mdm.build(design, excitation, None, reading.model).model
    multi_dof_response.run(model, replace(reading.settings, duration_s=1e-3, rms_window_s=None))
