"""Single-pair FE mesh stiffness of the paper's tooth pair (coarse meshes).

References: the order of magnitude of the paper (single pair ~ 1e8-1e9 N/m; comprehensive
mean 1.09e9 N/m over about 4 pairs), static equilibrium (torque = sum of contact forces x
lever arms), and a second method for the same position: the contact forces applied as
loads to the full bodies, solved directly (no influence matrix), must close the gaps of the
active cells.
"""
import numpy as np
import pytest

import pipeline
from design.errors import DesignError
from design.loader import load_design
from fem import single_pair as MS
from fem import stiffness_stage as stage
from validation.single_position import one_position

from conftest import PAPER

COARSE = {("mesh", "contact_size_factor"): "1.2", ("mesh", "size_max_mm"): "5.0", ("fe", "positions"): "4"}


@pytest.fixture(scope="module")
def pair():
    return one_position(load_design(PAPER), 1.2)


@pytest.mark.slow
def test_stiffness_positive_and_of_the_papers_order(pair):
    r = pair["res"]
    assert r.n_active > 3 and r.method == "pdas"
    assert 3e7 < r.K_N_per_m < 3e9
    assert r.delta_m > 0 and r.rotation_rad > 0


@pytest.mark.slow
def test_torque_equilibrium(pair):
    r = pair["res"]
    assert r.torque_N_m == pytest.approx(pair["T"], rel=1e-9)
    # the contact forces' resultant along N ~ T / R (the cells' lever arms and normals differ
    # a little from the TCA point's); F_N is T / R by definition
    assert r.F_N == pytest.approx(pair["T"] / r.lever_arm_m, rel=1e-12)
    assert r.F_along_N_N == pytest.approx(r.F_N, rel=0.08)
    assert r.F_along_N_N <= r.F_sum_N


@pytest.mark.slow
def test_direct_solve_closes_the_gaps(pair):
    """Second method: loads on the full bodies, direct solves, P2 interpolation of u.n."""
    r = pair["res"]
    s1, s2 = pair["s"]
    cd = MS.contact_data(pair["pair"], pair["phi"], s1, s2, pair["T"], pair["E"], pair["nu"], pair["spacing"],
                         r.grid_scale, 3)
    lam = r.pressure_Pa * cd["area"]
    W1, W2 = cd["W"]
    un = 0.0
    for body, W, s in ((pair["bodies"][0], W1, s1), (pair["bodies"][1], W2, s2)):
        light = {k: v for k, v in body.items() if k != "surface"}
        f = MS.body_fields(light, [(s["nodes"], W.T @ lam, s["normals"])], pair["E"], pair["nu"])
        u = f["displacement_m"][0].astype(float)           # (n_nodes, 3)
        u_n = np.einsum("ij,ji->i", u[s["nodes"]], s["normals"])   # outward normal displacement
        un = un - W @ u_n          # inward (-n) motion of the flank under the contact forces
    w = cd["g0"] - cd["m"] * r.rotation_rad + un
    act = r.active
    # gaps of active cells close to within 2 % of the approach; open cells stay open
    assert np.max(np.abs(w[act])) < 0.02 * r.delta_m
    assert np.min(w[~act], initial=0.0) > -0.02 * r.delta_m


def test_preflight_rejects_p1_and_oversized_meshes(design_variant):
    bad = load_design(design_variant({("mesh", "element_order"): "1", ("fe", "max_dofs"): "1000"}, name="bad_fe"))
    with pytest.raises(DesignError) as e:
        stage.preflight(bad)
    msg = str(e.value)
    assert "[mesh] element_order = 1" in msg and "max_dofs" in msg


def test_preflight_rejects_contact_size_above_size_max(design_variant):
    bad = load_design(design_variant({("mesh", "contact_size_factor"): "5.0", ("mesh", "size_max_mm"): "0.5"},
                                     name="bad_sizes"))
    with pytest.raises(DesignError, match="contact_size_factor"):
        stage.preflight(bad)


def test_bad_fe_input_exits_2_and_writes_nothing(design_variant, tmp_path, capsys):
    path = design_variant({("fe", "max_dofs"): "1000"}, name="tiny_dofs")
    cache, results = tmp_path / "cache", tmp_path / "results"
    code = pipeline.main(["--design", str(path), "--stage", "stiffness", "--cache-dir", str(cache),
                          "--results-dir", str(results), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert "max_dofs" in err
    assert not (results / "tiny_dofs" / "stiffness").exists()


def test_preflight_refuses_a_mesh_larger_than_the_memory_and_counts_the_page_cache(design_variant, monkeypatch,
                                                                                   tmp_path):
    from fem import sizing
    # a machine with 2 GB free and 18 GB of page cache the kernel gives back: 20 GB available
    info = tmp_path / "meminfo"
    info.write_text("MemTotal:       24000000 kB\nMemFree:         2000000 kB\n"
                    "MemAvailable:   20000000 kB\nCached:         18000000 kB\n")
    assert sizing._available_ram(str(info)) == 20000000 * 1024
    assert sizing._available_ram(str(tmp_path / "absent")) > 0          # elsewhere: the free pages
    design = load_design(design_variant(COARSE, name="coarse"))
    monkeypatch.setattr(sizing, "_available_ram", lambda: 1e8)        # a 100 MB machine
    with pytest.raises(DesignError, match=r"\[mesh\] the largest tooth mesh .* GB"):
        stage.preflight(design)


def test_coarse_variant_preflight_passes(design_variant):
    stage.preflight(load_design(design_variant(COARSE, name="coarse")))


@pytest.mark.slow
def test_independent_coarser_mesh_gives_the_same_stiffness(pair):
    """Second method: both teeth meshed again, independently, at h = 1.6 b (vs 1.2 b)."""
    coarse = one_position(pair["design"], 1.6, i=pair["i"], spacing=pair["spacing"])
    assert coarse["bodies"][0]["n_dofs"] < 0.8 * pair["bodies"][0]["n_dofs"]
    r = coarse["res"]
    # 1.6 b against 1.2 b: 4.5 % apart on the 160 deg layout (1.1879e8 / 1.1367e8 N/m; the 0.6 b
    # default gives 1.11e8 there), 2 % on HX2: coarse-mesh discretisation, converging (docs/fem.md)
    assert r.K_N_per_m == pytest.approx(pair["res"].K_N_per_m, rel=0.06)
    assert r.K_N_per_m > pair["res"].K_N_per_m           # coarser is stiffer (monotone convergence)


def test_a_point_is_on_the_meshed_flank_within_its_facets_own_offset():
    """A flank facet the P2 repair straightened is a chord, off the analytic flank by its sag (the
    surface's ``offset`` at its mid-side nodes): contact points located on it count as on the
    meshed flank within that sag; on a facet that follows the flank, only within the tolerance."""
    sag = 300e-6
    surface = dict(nodes=np.arange(12), table=np.array([[0, 1, 2, 3, 4, 5], [6, 7, 8, 9, 10, 11]]),
                   offset=np.where(np.arange(12) == 4, sag, 0.0))
    facet = np.array([0, 0, 1, 1])
    dist = np.array([250e-6, 400e-6, 250e-6, 10e-6])
    on = MS._on_meshed_flank(surface, (facet, None, None, dist), 20e-6)
    np.testing.assert_array_equal(on, [True, False, False, True])
    restricted = MS.restrict_surface(dict(surface, X=np.zeros((3, 12)), normals=np.zeros((3, 12)),
                                          G=np.eye(12), G_far=None), np.zeros(3), 1.0)
    np.testing.assert_array_equal(restricted["offset"], surface["offset"])
