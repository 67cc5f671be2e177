"""Every design file shipped under designs/ loads and passes the design checks, its [design]
name is its file name (the results folder a user looks for), and each variant differs from the
design it extends only in what it lists (paper-gear-coupled: the [ltca] coupling members)."""
import json
from dataclasses import asdict
from pathlib import Path

import pytest

from design.loader import load_design

ROOT = Path(__file__).resolve().parent.parent
SHIPPED = sorted((ROOT / "designs").glob("*.toml"))


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_a_shipped_design_loads_under_its_file_name(path):
    assert load_design(str(path), []).name == path.stem


def test_the_gear_coupled_variant_is_the_default_with_the_gear_coupled():
    base, variant = load_design(str(ROOT / "designs" / "paper.toml"), []), \
        load_design(str(ROOT / "designs" / "paper-gear-coupled.toml"), [])
    assert list(base.ltca.coupling_members) == ["pinion"]
    assert list(variant.ltca.coupling_members) == ["pinion", "gear"]
    same = load_design(str(ROOT / "designs" / "paper-gear-coupled.toml"), ['ltca.coupling_members=["pinion"]'])
    assert _values(same) == _values(base)


def _values(design) -> str:
    """Every section's values but [design]'s (name, description), as text (NaN equal to NaN)."""
    return json.dumps({n: asdict(r) for n, r in design.sections if n != "design"}, sort_keys=True)
