"""The paper's parameter tables (section 4 and 5), for any contact-force series (from a dynamics
run or a measurement; the irregularity and wind studies of Tables 3 and 5 vary that series itself):

- :func:`material_table` — spark rate per contact-wire material (§4.3, Table 7, Figure 19);
- :func:`current_table` — spark rate at the mean current of each operating state (§4.2, Table 6);
- :func:`contact_resistance_grid` — contact resistance over the verification rig's force and
  current ranges (§5, Table 8, Figure 20).
"""

from __future__ import annotations

import numpy as np
import polars as pl

from ..materials import wire_materials
from ..spark import contact_resistance, spark_rate
from .paper import PAPER_STATE_CURRENTS_A


def _row(result) -> dict:
    return {
        "eta": result.eta,
        "eta_ci_low": result.eta_ci[0],
        "eta_ci_high": result.eta_ci[1],
        "expected_eta": result.expected_eta,
        "contact_loss_fraction": result.contact_loss_fraction,
    }


def material_table(force_n, current_a, *, materials=None, repetitions: int = 20, seed: int = 0, **kwargs) -> pl.DataFrame:
    """η for each contact-wire material (default: every built-in one), same force and current.

    ``hardness_basis`` (in ``kwargs``, as for :func:`pcspark.spark_rate`) picks which hardness
    an alloy's H is; the table says which one each row used.
    """
    names = list(wire_materials()["name"]) if materials is None else list(materials)
    rows = []
    for name in names:
        r = spark_rate(force_n, current_a, material=name, repetitions=repetitions, seed=seed, **kwargs)
        p = r.parameters
        rows.append(
            {
                "material": name,
                "hardness_mpa": p["hardness_pa"] / 1e6,
                "hardness_basis": p["hardness_basis"],
                "rho_wire_ohm_m": p["rho_wire_ohm_m"],
                **_row(r),
            }
        )
    return pl.DataFrame(rows)


def current_table(force_n, state_currents_a: dict[str, float], *, repetitions: int = 20, seed: int = 0, **kwargs) -> pl.DataFrame:
    """η at the mean current of each operating state, the force series held fixed (Table 6)."""
    force = np.asarray(force_n, dtype=float)
    rows = []
    for state, current in state_currents_a.items():
        r = spark_rate(force, np.full(force.size, float(current)), repetitions=repetitions, seed=seed, **kwargs)
        rows.append({"state": state, "mean_current_a": float(current), **_row(r)})
    return pl.DataFrame(rows)


def contact_resistance_grid(
    force_n=np.linspace(30.0, 130.0, 11),
    current_a=np.linspace(12.0, 60.0, 5),
    *,
    n_spots: float = 11.5,
    hardness_pa: float = 359e6,
    rho_strip_ohm_m: float = 7e-6,
    rho_wire_ohm_m: float = 2.39e-8,
    mu: float = 0.85,
) -> pl.DataFrame:
    """Contact resistance (eq. 2, 7, 8) over the rig's ranges of Table 8 (30–130 N, 12–60 A).

    The model's resistance depends on force (R ∝ F^-1/2) and not on current; the current column
    is kept so the table lines up with the experiment's grid.
    """
    f, i = np.meshgrid(np.asarray(force_n, float), np.asarray(current_a, float), indexing="ij")
    r = contact_resistance(f, n_spots, hardness_pa, rho_strip_ohm_m, rho_wire_ohm_m, mu=mu)
    return pl.DataFrame({"force_n": f.ravel(), "current_a": i.ravel(), "resistance_ohm": r.ravel()})


__all__ = ["material_table", "current_table", "contact_resistance_grid"]
