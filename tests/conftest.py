"""Shared fixtures: the default design's text, and a way to write a variant of it."""
import os
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "designs" / "paper.toml"

# One BLAS thread in tests: the machines are small and shared.
for _k in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ.setdefault(_k, "1")


def edit_toml(text: str, table: str, key: str, value: str | None) -> str:
    """Set (or, with value None, delete) ``key`` in ``[table]`` of a TOML text (line-based)."""
    lines = text.splitlines(keepends=True)
    head = next(i for i, ln in enumerate(lines) if re.match(rf"\[{re.escape(table)}\]", ln))
    end = next((i for i in range(head + 1, len(lines)) if re.match(r"\[[A-Za-z]", lines[i])), len(lines))
    new = [] if value is None else [f"{key} = {value}\n"]
    for i in range(head + 1, end):
        if re.match(rf"{re.escape(key)}\s*=", lines[i]):
            return "".join(lines[:i] + new + lines[i + 1:])
    if value is None:
        raise KeyError(f"{table}.{key} not in the text")
    return "".join(lines[:head + 1] + new + lines[head + 1:])


@pytest.fixture
def design_variant(tmp_path):
    """``design_variant({(table, key): value_text_or_None, ...}, name=...)`` -> path of an edited copy."""
    def make(changes=None, name="variant", text=None):
        text = PAPER.read_text() if text is None else text
        text = text.replace('name = "paper"', f'name = "{name}"', 1)
        for (table, key), value in (changes or {}).items():
            text = edit_toml(text, table, key, value)
        path = tmp_path / f"{name}.toml"
        path.write_text(text)
        return path
    return make
