"""Speed sweeps against independent references: the damped oscillator's closed-form frequency
response, a harmonic-balance (Hill) solution with the time-varying stiffness, and the single-speed
dynamics stage; the stage's files, its per-run cache and its refusals."""
import csv
import json
import numpy as np
import pytest

import pipeline
from design.loader import load_design
from design.errors import DesignError
from dynamics import readings as R
from dynamics import dynamics_stage
from validation import sweep as V
from dynamics.sweep import sweep_stage
from dynamics.sweep import speed_sweep as SW
from dynamics.sweep.runs import RunStore, round_slices
from excitation import excitation_stage
from runner.cache import Cache
from runner.context import StageContext

from conftest import ROOT, edit_toml, write_variant
from test_dynamics_stage import InlineContext

# HX1 on the paper's Table 2 stiffness: no FE stage before the sweep
HX1 = edit_toml((ROOT / "designs" / "hx1.toml").read_text(), "excitation", "stiffness_source", '"paper-table2"')


def test_linear_oscillator_matches_closed_form_frequency_response():
    """Constant k, backlash never reached: m y'' + c y' + k y = F0 + m E w^2 sin(w t) has the steady
    response X sin(w t - phi); the first harmonic (amplitude and phase) within 0.5 % at every speed,
    up sweep (continuation) and from static equilibrium."""
    rows = V.linear_oscillator(speeds=25)
    assert len(rows) == 50
    for r in rows:
        assert r["contact_loss_fraction"] == 0.0
        assert r["error"] <= 5e-3, r
        assert abs(r["rms_error"]) <= 5e-3, r


def test_time_varying_stiffness_matches_harmonic_balance():
    """Table 2 k(t) with a small e(t) and 6 x the torque (no separation): RMS of the x fluctuation and
    the first harmonic against the harmonic-balance solution, within 1 % at every speed."""
    rows = V.time_varying_stiffness(speeds=20)
    for r in rows:
        assert r["contact_loss_fraction"] == 0.0 and r["period"] == 1, r
        assert r["hb_truncation"] < 1e-9
        assert abs(r["rms_error"]) <= 1e-2 and r["h1_error"] <= 1e-2, r
        assert abs(r["mean_error"]) <= 1e-4, r


def test_jump_speeds_match_harmonic_balance_folds():
    """The backlash (single-sided impacts, softening primary resonance): the up sweep jumps up and the
    down sweep jumps down where the harmonic-balance branch folds, within 3 % (grid step 0.6 %)."""
    rows = V.jump_speeds(speeds=120)
    assert [r["direction"] for r in rows] == ["up", "down"]
    for r in rows:
        assert r["folds"] == 2 and r["backside_fraction_max"] == 0.0
        assert abs(r["error"]) <= 0.03, r
        lo, hi = sorted((r["speed_from_rpm"], r["speed_to_rpm"]))
        assert lo - (hi - lo) <= r["fold_speed_rpm"] <= hi + (hi - lo), r
    assert rows[0]["amplitude_to_m"] > 2 * rows[0]["amplitude_from_m"]          # up: jump up
    assert rows[1]["amplitude_to_m"] < 0.5 * rows[1]["amplitude_from_m"]        # down: jump down


def _sweep_variant(tmp_path, name, speeds_rpm, extra=None):
    changes = {("sweep", "speed_min_rpm"): repr(float(speeds_rpm[0])), ("sweep", "speed_max_rpm"): repr(float(speeds_rpm[-1])),
               ("sweep", "speeds"): str(len(speeds_rpm)), ("sweep", "settle_mesh_periods"): "40",
               ("sweep", "record_mesh_periods"): "30", ("sweep", "regime_speeds"): "0"}
    changes.update(extra or {})
    return load_design(write_variant(tmp_path, changes, name=name, text=HX1 + "\n[sweep]\n"))


def test_sweep_from_equilibrium_equals_the_dynamics_stage(tmp_path):
    """At 2000 r/min (in contact) and 12000 r/min (period-1 impacts on both flanks) the sweep's run from
    static equilibrium equals the dynamics stage run at that speed for the same time, to round-off
    (the stage's speed passes through rad/s: it differs from the sweep's by an ulp)."""
    speeds = [2000.0, 12000.0]
    design = _sweep_variant(tmp_path, "sw", speeds, {("sweep", "directions"): '["equilibrium"]'})
    result = sweep_stage.compute(design, {"excitation": excitation_stage.compute(design, {}, None)}, InlineContext())
    for n, row in zip(speeds, result.rows["equilibrium"]):
        T = 60.0 / (n * 9)
        t_end = round(70 * T / 1e-6) * 1e-6
        single = write_variant(tmp_path, {("load", "speed_pinion_rpm"): repr(n), ("dynamics", "duration_s"): repr(t_end),
                                          ("dynamics", "steady_state_start_s"): repr(40 * T)},
                               name=f"single{int(n)}", text=HX1)
        d1 = load_design(single)
        out = dynamics_stage.compute(d1, {"excitation": excitation_stage.compute(d1, {}, None)},
                                     InlineContext()).readings[R.PHYSICAL]
        for key, ref in (("x_rms_m", "x_rms_m"), ("F_rms_N", "F_rms_N"), ("F_max_N", "F_max_N"),
                         ("x_mean_m", "x_mean_m"), ("dynamic_factor", "dynamic_factor"),
                         ("contact_loss_fraction", "contact_loss_fraction"),
                         ("backside_fraction", "back_side_contact_fraction")):
            assert row[key] == pytest.approx(getattr(out, ref), rel=1e-9, abs=1e-300), (n, key)
    assert result.rows["equilibrium"][1]["backside_fraction"] > 0.1      # the rattling case


def test_sweep_stage_outputs_cache_reuse_and_hysteresis(tmp_path):
    """Files and columns; a widened range reuses every speed already computed; the up and down
    sweeps of the paper pair differ past the primary resonance (jumps)."""
    n_res = 17056.632435414205
    grid = list(np.linspace(0.85, 1.0, 16) * n_res)
    design = _sweep_variant(tmp_path, "swc", grid[:11], {("sweep", "regime_speeds"): "4",
                                                        ("sweep", "regime_torque_factors"): "[0.5, 1.0]"})
    excitation = excitation_stage.compute(design, {}, None)
    ctx = StageContext("sweep", "k1", Cache(tmp_path / "cache"), quiet=True)
    first = sweep_stage.compute(design, {"excitation": excitation}, ctx)
    # shared runs are done once: the torque-1 map runs and the sweeps' first runs are equilibrium runs
    assert ctx.items_computed == 3 * 11 + 4 - 2 and ctx.items_cached == 4 + 2
    wide = _sweep_variant(tmp_path, "swc", grid, {("sweep", "regime_speeds"): "0"})
    ctx2 = StageContext("sweep", "k2", Cache(tmp_path / "cache"), quiet=True)
    second = sweep_stage.compute(wide, {"excitation": excitation}, ctx2)
    # cached: 11 equilibrium runs and the up chain's 11-run prefix; the new top speed is shared by down and equilibrium
    assert ctx2.items_cached == 2 * 11 + 1 and ctx2.items_computed == 3 * 16 - 23
    for d in ("up", "equilibrium"):
        for a, b in zip(first.rows[d], second.rows[d][:11]):
            assert a == b
    up = [r["x_fluctuation_rms_m"] for r in second.rows["up"]]
    down = [r["x_fluctuation_rms_m"] for r in second.rows["down"]]
    assert max(abs(u / d - 1) for u, d in zip(up, down)) > 0.5              # hysteresis
    assert second.jumps["up"] and second.jumps["down"]
    out = tmp_path / "out"
    out.mkdir()
    sweep_stage.write(first, out, design)
    rows = list(csv.DictReader(open(out / "sweep.csv")))
    assert list(rows[0])[:9] == ["speed_rpm", "direction", "x_rms_m", "F_rms_N", "F_max_N", "dynamic_factor",
                                 "contact_loss_fraction", "backside_fraction", "period_mesh_periods"]
    assert len(rows) == 33 and {r["direction"] for r in rows} == {"up", "down", "equilibrium"}
    s = json.loads((out / "summary.json").read_text())
    assert s["speeds"] == 11 and "jump_speeds_rpm" in s["up"] and s["resonance_speed_rpm"] == pytest.approx(n_res)
    for name in ("frequency_response", "bifurcation", "regime_map"):
        assert (out / f"{name}.png").stat().st_size > 5000
    assert "Speed sweep" in (out / "sweep.md").read_text()


@pytest.mark.parametrize("change, word", [
    ({("sweep", "speed_max_rpm"): "400000.0"}, "steps per mesh period"),
    ({("sweep", "reading"): '"as-printed"'}, "settle_mesh_periods"),
    ({("sweep", "speed_min_rpm"): "9000.0", ("sweep", "speed_max_rpm"): "5000.0"}, "speed_max_rpm"),
    ({("sweep", "record_mesh_periods"): "10"}, "record_mesh_periods"),
])
def test_bad_sweep_is_refused_with_exit_2(tmp_path, capsys, change, word):
    path = write_variant(tmp_path, change, name="bad", text=HX1 + "\n[sweep]\n")
    code = pipeline.main(["--design", str(path), "--stage", "sweep", "--dry-run", "--cache-dir", str(tmp_path / "c")])
    err = capsys.readouterr().err
    assert code == 2 and "[sweep]" in err and word in err, err
    with pytest.raises(DesignError):
        design = load_design(path)
        sweep_stage.preflight(design)


def test_run_store_keeps_a_round_in_one_file(tmp_path):
    """A round of runs is one file; a new store (a later run) finds every run of it; force ignores them."""
    cache = Cache(tmp_path / "cache")
    values = {f"k{i}": (np.full(3, float(i)), np.arange(4.0) + i) for i in range(50)}
    RunStore(cache).put_many(values)
    assert len(list((tmp_path / "cache" / "sweep" / "runs.items").glob("*.pkl"))) == 1
    later = RunStore(cache)
    for k, (st, pc) in values.items():
        got = later.get(k)
        assert np.array_equal(got[0], st) and np.array_equal(got[1], pc)
    assert later.get("absent") is None and RunStore(cache, force=True).get("k3") is None


def test_rounds_keep_every_worker_busy():
    """The default design's plan shape (500 speeds 0.1-1.5 n_res up, down and from equilibrium, 6 x 50 map
    runs; a run's cost ~ 1 / speed): every run in one round, each chain's slices in consecutive rounds in
    order, and the rounds dealt to 2 workers by longest processing time (as the ensemble call deals them)
    take within 1 % of the lower bound max(total / 2, sum over rounds of the costliest chain slice)."""
    speeds = np.linspace(0.1, 1.5, 500)
    cost = np.concatenate([1 / speeds] * 3 + [1 / speeds[::10]] * 6)
    n = len(speeds)
    chains = [list(range(n)), list(range(2 * n - 1, n - 1, -1))] + [[r] for r in range(2 * n, cost.size)]
    rounds = round_slices(chains, 20, cost, 2)
    placed = sorted(r for part in rounds for _j, seg in part for r in seg)
    assert placed == list(range(cost.size))
    for j in (0, 1):
        pieces = [(i, seg) for i, part in enumerate(rounds) for jj, seg in part if jj == j]
        assert [i for i, _ in pieces] == list(range(len(pieces)))
        assert [r for _i, seg in pieces for r in seg] == chains[j]
    makespan, chain_bound = 0.0, 0.0
    for part in rounds:
        costs = [float(cost[seg].sum()) for _j, seg in part]
        order, ptr = SW.deal(costs, 2)
        makespan += max(sum(costs[k] for k in order[ptr[w]:ptr[w + 1]]) for w in range(2))
        chain_bound += max([c for (j, _seg), c in zip(part, costs) if j in (0, 1)], default=0.0)
    assert makespan <= 1.01 * max(cost.sum() / 2, chain_bound)
