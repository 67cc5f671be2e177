"""The stiffness stage's guard: refuse [mesh] / [fe] input that cannot work, before any meshing
(element order, contact size against the far field, DOFs, solver choice, factorisation memory),
and the message for a mesh gmsh could not make after all (:func:`meshing_failed`)."""
from __future__ import annotations

import os

import numpy as np

from design.errors import DesignError
from design.fields import UNIT_SCALE
from design.mesh import SECTION as MESH

from fem.problem import fe_positions, pair_of, path_and_spec
from .tooth_mesh import estimate_dofs

#: PARDISO factor memory per DOF of a P2 tooth mesh [bytes] (notes: 67k DOFs 1.4 GB, 238k 6.0 GB)
PARDISO_BYTES_PER_DOF = 25e3
SUPERLU_MAX_DOFS = 60_000     # [fe] solver = "scipy": above this SuperLU takes minutes per body (docs/fem.md)


def memory_estimate(dofs: int) -> float:
    """PARDISO factor memory [bytes] for a P2 tooth mesh of ``dofs`` unknowns (measured rate)."""
    return PARDISO_BYTES_PER_DOF * dofs


def _available_ram(meminfo: str = "/proc/meminfo") -> float:
    """Memory a new process can use [bytes]: Linux's MemAvailable (free pages plus the page cache
    and buffers the kernel gives back on demand); elsewhere the free pages.  The free pages alone
    read a few GB on a machine whose cache holds the rest, and refused runs that fit."""
    try:
        with open(meminfo) as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024.0
    except OSError:
        pass
    try:
        return float(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover
        return 8e9


def check(design):
    """Refuse [mesh] / [fe] input that cannot work, before any meshing."""
    problems = []
    m, fe = design.mesh, design.fe
    if m.element_order != 2:
        problems.append(f"[mesh] element_order = {m.element_order}: only 2 (curved P2 tetrahedra) is supported; "
                        "P1 contact stiffness stalls several per cent too stiff (docs/fem.md)")
    try:
        pair = pair_of(design)
        phi_fe = fe_positions(design, pair)
        _, paths, spec, ext, _ = path_and_spec(design, pair, phi_fe)
        b = ext.b_m
    except DesignError:
        raise
    except Exception as exc:  # geometry problems are the tca stage's to report in detail
        raise DesignError(design.path, [f"[gear]/[fe]: the contact analysis needed to size the mesh failed: {exc}"]) from None
    if spec.h_contact > m.size_max_m:
        problems.append(f"[mesh] contact_size_factor = {m.contact_size_factor:g} gives a contact element size "
                        f"{spec.h_contact * 1e3:.3f} mm larger than size_max_mm = {m.size_max_m * 1e3:g}; "
                        f"allowed contact_size_factor <= {m.size_max_m / float(np.min(b)):.3f}")
    total = 0
    for w in ("pinion", "gear"):
        n = estimate_dofs(pair, w, spec, paths[w])
        total = max(total, n)
        if n > fe.max_dofs:
            problems.append(f"[mesh] sizes give about {n:,} DOFs for the {w} (h = {spec.h_contact * 1e3:.3f} mm on the "
                            f"path), more than [fe] max_dofs = {fe.max_dofs:,}; raise contact_size_factor or "
                            f"size_max_mm, or max_dofs")
    if fe.solver == "scipy" and total > SUPERLU_MAX_DOFS:
        problems.append(f"[fe] solver = 'scipy' with about {total:,} DOFs per tooth: SciPy's SuperLU takes minutes "
                        f"per body beyond ~30k DOFs here (70k > 240 s, against 3.5 s for PARDISO; docs/fem.md); "
                        f"allowed with 'scipy': at most {SUPERLU_MAX_DOFS:,} DOFs (raise contact_size_factor / "
                        "size_max_mm) or [fe] solver = 'pardiso'")
    need = memory_estimate(total)
    avail = _available_ram()
    if need > 0.8 * avail:
        problems.append(f"[mesh] the largest tooth mesh (about {total:,} DOFs) needs about {need / 1e9:.1f} GB for its "
                        f"factorisation; {avail / 1e9:.1f} GB are available; raise contact_size_factor or size_max_mm")
    if problems:
        raise DesignError(design.path, problems)


def meshing_failed(design, spec, exc) -> DesignError:
    """The bad-input error (exit 2) for a tooth gmsh could not mesh: what failed, and the [mesh]
    keys that change the mesh, with their values now and their allowed ranges."""
    now = ", ".join(f"{f.key} = {getattr(design.mesh, f.si) / UNIT_SCALE[f.unit]:g} (allowed {f.low:g} to {f.high:g})"
                    for f in MESH.fields if f.key in ("contact_size_factor", "size_max_mm", "growth"))
    return DesignError(design.path, [
        f"[mesh]: meshing failed at the {exc.stage} step: {exc.detail}; with element size "
        f"{spec.h_contact * 1e3:.3f} mm on the contact path and {spec.h_max * 1e3:g} mm far from it. "
        f"Change [mesh] contact_size_factor first (a coarser or finer contact mesh), else size_max_mm or "
        f"growth; now {now}"])
