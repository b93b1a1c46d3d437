"""Contact-wire and strip materials (the table lives in the Rust core, with sources)."""

from __future__ import annotations

from dataclasses import dataclass

import polars as pl

from . import _core
from ._arrays import text


@dataclass(frozen=True)
class WireMaterial:
    """A contact-wire material, built-in or user-defined.

    Parameters
    ----------
    name : str
        Short name.
    hardness_pa : float
        Hardness H of the softer contact member, Pa (eq. 7).
    resistivity_ohm_m : float
        Wire resistivity ρ2, Ω·m.
    boiling_k : float
        Boiling point θG, K (2835 K for copper and its dilute alloys).
    """

    name: str
    hardness_pa: float
    resistivity_ohm_m: float
    boiling_k: float = 2835.0
    family: str = "user"
    solidus_k: float | None = None
    source: str = "user-defined"


def wire_material(name: str) -> WireMaterial:
    """The built-in contact-wire material ``name`` (case-insensitive)."""
    d = _core.wire_material(text("material", name))
    return WireMaterial(**d)


def strip_resistivity(name: str) -> float:
    """Resistivity ρ1 (Ω·m) of the built-in strip material ``name``."""
    return _core.strip_resistivity(text("strip", name))


def wire_materials() -> pl.DataFrame:
    """The built-in contact-wire table: name, family, hardness_pa, resistivity_ohm_m, boiling_k,
    solidus_k, source."""
    return pl.DataFrame(_core.wire_materials())


def strip_materials() -> pl.DataFrame:
    """The built-in pantograph-strip table: name, resistivity_ohm_m, source."""
    return pl.DataFrame(_core.strip_materials())


__all__ = ["WireMaterial", "wire_material", "strip_resistivity", "wire_materials", "strip_materials"]
