"""Declarative fields of a design file: key with its unit, SI name, type, range.

A design file key states its unit (``face_width_pinion_mm``); the loaded,
frozen object states the SI unit (``face_width_pinion_m``). Each section of
the file is a :class:`Section`: an ordered tuple of :class:`Field` s. The
conversion to SI happens once, in :func:`Field.to_si`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field as dc_field, make_dataclass

#: Scale factors from a file unit to SI, keyed by the unit suffix of the key.
UNIT_SCALE = {
    "mm": 1e-3, "um": 1e-6, "m": 1.0,
    "deg": math.pi / 180.0, "rad": 1.0,
    "rpm": 2.0 * math.pi / 60.0,
    "GPa": 1e9, "MPa": 1e6, "Pa": 1.0,
    "Nm": 1.0, "N": 1.0, "N_per_m": 1.0, "N_s_per_m": 1.0,
    "kg": 1.0, "kg_m2": 1.0, "kg_per_m3": 1.0, "s": 1.0, "Hz": 1.0,
    "": 1.0,
}

MISSING = object()


@dataclass(frozen=True)
class Field:
    """One key of a design section.

    Parameters
    ----------
    key : str
        Key in the TOML file, with its unit suffix (``torque_pinion_Nm``).
    si : str
        Attribute name on the loaded object, with its SI unit (``torque_pinion_N_m``).
    kind : type
        ``float``, ``int``, ``bool``, ``str`` or ``list`` (a list of floats).
    doc : str
        What it is, and where its value comes from.
    unit : str
        File unit, one of :data:`UNIT_SCALE`.
    low, high : float, optional
        Allowed range in file units.
    low_open, high_open : bool
        Whether the bounds are exclusive.
    choices : tuple of str
        Allowed values of a ``str`` field.
    item : type
        Element type of a ``list`` field (``float`` or ``str``).
    default : object
        Value when the key is absent; :data:`MISSING` makes the key required.
    """

    key: str
    si: str
    kind: type
    doc: str
    unit: str = ""
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    choices: tuple = ()
    default: object = MISSING
    item: type = float

    @property
    def required(self) -> bool:
        return self.default is MISSING

    def range_text(self) -> str:
        """The allowed range in words, for error messages."""
        if self.choices:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        lo = "" if self.low is None else f"{self.low:g} {'<' if self.low_open else '<='} "
        hi = "" if self.high is None else f" {'<' if self.high_open else '<='} {self.high:g}"
        if not lo and not hi:
            return f"any {self.kind.__name__}"
        unit = f" {self.unit}" if self.unit else ""
        return f"{lo}{self.key}{hi}{unit}".strip()

    def in_range(self, value) -> bool:
        values = value if isinstance(value, list) else [value]
        for v in values:
            if isinstance(v, str):
                continue
            if self.low is not None and (v < self.low or (self.low_open and v == self.low)):
                return False
            if self.high is not None and (v > self.high or (self.high_open and v == self.high)):
                return False
        return True

    def to_si(self, value):
        """Convert a checked file value to SI."""
        scale = UNIT_SCALE[self.unit]
        if self.kind is float:
            return float(value) * scale
        if self.kind is list:
            return tuple(float(v) * scale if self.item is float else v for v in value)
        return value


@dataclass(frozen=True)
class Section:
    """A table of the design file: its name, its fields, and what it is for."""

    name: str
    doc: str
    fields: tuple = dc_field(default_factory=tuple)

    def keys(self) -> list[str]:
        return [f.key for f in self.fields]

    def record_type(self):
        """A frozen dataclass type holding this section's SI values."""
        return make_dataclass(
            self.name.capitalize() + "Section",
            [(f.si, object) for f in self.fields],
            frozen=True,
        )
