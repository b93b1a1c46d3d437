"""Figure 20 / Table 8 comparison and the kernel-consistency helpers (study/tables.py)."""

import math
from statistics import NormalDist

import numpy as np
import pytest

from pcspark.errors import ParameterError
from pcspark.study.paper import FIGURE_20_ERROR_PCT, TABLE_3, TABLE_5, TABLE_6
from pcspark.study.tables import (
    fig20_comparison,
    fig20_summary,
    kernel_consistency,
    paper_inconsistency,
    rescale_force,
    threshold_force_n,
)

PHI = NormalDist()


def _spot_pmf(mean=11.5, std=1.0, lo=3, hi=20):
    """Independent reference of the paper's n: N(11.5, 1) rounded, clamped to [3, 20]."""
    cdf = lambda x: PHI.cdf((x - mean) / std)  # noqa: E731
    pmf = {k: cdf(k + 0.5) - cdf(k - 0.5) for k in range(lo + 1, hi)}
    pmf[lo], pmf[hi] = cdf(lo + 0.5), 1.0 - cdf(hi - 0.5)
    return pmf


def _normal_eta(mean_n, std_n, current_a):
    """E[η] of a normal force: Σ_n p(n) Φ((F_c(I, n) − mean)/σ)."""
    return sum(p * PHI.cdf((float(threshold_force_n(current_a, n_spots=n)) - mean_n) / std_n) for n, p in _spot_pmf().items())


# --- Figure 20 / Table 8 -------------------------------------------------------------------

def test_fig20_resistance_matches_hand_calculation_and_holm():
    t = fig20_comparison()
    assert t.height == 55
    at30 = t.filter(t["force_n"] == 30.0)
    # Reference notes §3.5: Holm R with n = 11.5 at 30 N is 2.93 mΩ, the same at every current.
    assert at30["resistance_ohm"].to_numpy() == pytest.approx(2.93e-3, abs=0.005e-3)
    assert np.ptp(at30["resistance_ohm"].to_numpy()) == 0.0
    # n parallel spots of 1/n the area each: R = √(μ/n) × Holm's one-spot (ρ1+ρ2)/(4a), a = √(F/πH).
    a = math.sqrt(30.0 / (math.pi * 359e6))
    assert at30["holm_single_spot_ohm"][0] == pytest.approx((7e-6 + 2.39e-8) / (4 * a), rel=1e-12)
    assert at30["resistance_ohm"][0] / at30["holm_single_spot_ohm"][0] == pytest.approx(math.sqrt(0.85 / 11.5), rel=1e-12)
    # n = 9.5 and 13.5 scale R by √(11.5/n); θm at (60 A, 30 N) is 624 K (§3.5).
    assert at30["resistance_high_ohm"][0] / at30["resistance_ohm"][0] == pytest.approx(math.sqrt(11.5 / 9.5))
    assert at30.filter(at30["current_a"] == 60.0)["spot_temperature_k"][0] == pytest.approx(624.0, abs=1.0)


def test_fig20_summary_states_what_is_compared():
    s = {r["quantity"]: r for r in fig20_summary().iter_rows(named=True)}
    assert s["force exponent m of R ∝ F^-m"]["model"] == pytest.approx(0.5, abs=1e-9)
    assert s["largest change of R over the current range at one force"]["model"] == 0.0
    holm = s["Holm one-spot R at 80 N"]
    # The published 25–50 mΩ (pure carbon, 33 µΩ·m) scaled to the rig's 7 µΩ·m strip: 5.30–10.61 mΩ.
    assert (holm["reference_low"], holm["reference_high"]) == pytest.approx((25e-3 * 7 / 33, 50e-3 * 7 / 33))
    assert holm["reference_low"] < holm["model"] < holm["reference_high"]
    assert s["R at 80 N, n = mean"]["model"] < holm["reference_low"]
    scatter = s["R scatter from n = mean ± 2σ"]
    assert scatter["reference_high"] == FIGURE_20_ERROR_PCT["max"]
    assert scatter["model"] == pytest.approx(100 * (math.sqrt(11.5 / 9.5) - 1))
    assert s["contact voltage I·R at 30 N, 60 A"]["model"] == pytest.approx(60 * 2.927e-3, rel=1e-3)


# --- kernel consistency --------------------------------------------------------------------

def test_rescale_force_keeps_the_mean_and_hits_the_sigma_without_clipping():
    f = 120.0 + 40.0 * np.sin(np.arange(4000) * 0.01) + 5.0 * np.cos(np.arange(4000) * 0.37)
    g = rescale_force(f, 204.57)
    assert g.mean() == pytest.approx(f.mean(), rel=1e-12) and g.std() == pytest.approx(204.57, rel=1e-12)
    assert np.corrcoef(f, g)[0, 1] == pytest.approx(1.0) and g.min() < 0  # contact loss kept
    with pytest.raises(ParameterError, match="target_std_n = -1"):
        rescale_force(f, -1.0)
    with pytest.raises(ParameterError, match="constant series"):
        rescale_force(np.full(10, 100.0), 50.0)


def test_kernel_consistency_of_a_normal_series_is_the_normal_closed_form():
    q = np.array([PHI.inv_cdf((j + 0.5) / 20_000) for j in range(20_000)])
    force = 118.0 + 40.0 * q
    t = kernel_consistency(force, "table3", repetitions=2)
    assert t["irregularity_m"].to_list() == list(TABLE_3)
    for row in t.iter_rows(named=True):
        assert row["paper_eta"] == TABLE_3[row["irregularity_m"]][1]
        assert row["expected_eta"] == pytest.approx(_normal_eta(118.0, row["paper_std_n"], 300.0), abs=2e-4)
    w = kernel_consistency({k: force for k in TABLE_5}, "table5", repetitions=1)
    assert w["wind"].to_list() == list(TABLE_5) and np.all(np.diff(w.sort("paper_std_n")["expected_eta"].to_numpy()) > 0)
    with pytest.raises(ParameterError, match="table = 'table4'"):
        kernel_consistency(force, "table4")


# --- the paper's own inconsistency ---------------------------------------------------------

@pytest.mark.parametrize("force_n, current_a", [(30.0, 307.0), (70.0, 469.0), (100.0, 561.0), (130.0, 639.0)])
def test_threshold_force_inverts_the_notes_threshold_current(force_n, current_a):
    # Reference notes §1.5 (H = 359 MPa): I_c at 30/70/100/130 N = 307/469/561/639 A (to 1 A).
    f = float(threshold_force_n(current_a, hardness_pa=359e6))
    assert f == pytest.approx(force_n, rel=2 * 0.5 / current_a)


def test_tables_3_and_6_need_incompatible_forces():
    t = paper_inconsistency(samples=4000, phases=8)
    rows = {r["case"]: r for r in t.iter_rows(named=True)}
    t3, t5 = rows["A = 0.001 m"], rows["T5"]
    # Each solved mean reproduces its η by the independent closed form.
    for r in (t3, t5):
        assert _normal_eta(r["mean_needed_n"], r["paper_std_n"], r["current_a"]) == pytest.approx(r["paper_eta"], rel=0.03)
    # Same A, same σ, 300 vs 303.21 A: F_c moves by (303.21/300)² (+2.2 %), yet the means differ by 80 N.
    assert t5["threshold_force_n"] / t3["threshold_force_n"] == pytest.approx((303.21 / 300) ** 2)
    assert t3["mean_needed_n"] - t5["mean_needed_n"] > 70.0
    # The force that satisfies Table 3 gives T5 ≈ 0.03, not 0.150, with the mean or the 50 Hz current.
    assert t5["eta_table3_force"] < 0.04 and t5["eta_table3_force_50hz"] < 0.04 < TABLE_6["T5"][1]
