"""The paper's study tables."""

import numpy as np
import pytest

import pcspark
from pcspark.study import PAPER_STATE_CURRENTS_A, contact_resistance_grid, current_table, material_table

FORCE = 110.0 + 70.0 * np.sin(np.arange(30_000) * 0.011)


def test_spark_rate_rises_with_current_like_table_6():
    t = current_table(FORCE, PAPER_STATE_CURRENTS_A, repetitions=3)
    assert t["state"].to_list() == [f"T{k}" for k in range(1, 11)]
    ordered = t.sort("mean_current_a")["expected_eta"].to_numpy()
    assert np.all(np.diff(ordered) >= 0)


def test_material_table_orders_by_hardness():
    # Eq. 9: θm² − θ0² ∝ H (ρ1 + ρ2)², so η rises with H and, at equal H, with ρ2.
    t = material_table(FORCE, np.full(FORCE.size, 300.0), repetitions=2)
    by_h = t.sort(["hardness_mpa", "rho_wire_ohm_m"])["expected_eta"].to_numpy()
    assert np.all(np.diff(by_h) >= -1e-12) and t.height == len(pcspark.wire_materials())


def test_contact_resistance_grid_scales_as_inverse_root_force():
    g = contact_resistance_grid()
    assert g.height == 55
    r30 = g.filter(g["force_n"] == 30.0)["resistance_ohm"].to_numpy()
    r120 = g.filter(g["force_n"] == 120.0)["resistance_ohm"].to_numpy()
    assert np.allclose(r30, r30[0]) and r30[0] / r120[0] == pytest.approx(2.0, rel=1e-12)
