"""examples/paper_t1_t10.toml: the T1–T10 schedule with rates inferred from the paper's Table 6
(docs/grid.md, "The paper's schedule"). One full grid run (865 s simulated, ≈ 5–11 s wall)."""

import re
from pathlib import Path

import numpy as np
import polars as pl
import pytest

from pcspark.grid import example_config, paper_schedule_config, run_grid
from pcspark.study.paper import TABLE_6
from pcspark.study.tables import infer_state_rates

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]
PAPER, PHYSICAL = tomllib.loads(paper_schedule_config()), tomllib.loads(example_config())
RATED = ("T1", "T3", "T5", "T7", "T9")
# The inversion's power balance, checked at the physical rates (0.38 / 0.5 m/s²) against the full
# model (docs/grid.md), is within −1.4 … +8.4 % of it; the inferred rates should therefore give
# the paper's currents to within about that: 10 %.
BALANCE_TOLERANCE = 0.10


def _rates(config):
    return {s["name"]: s["rate_m_s2"] for s in config["driver"]["states"] if "rate_m_s2" in s}


def test_examples_link_is_the_shipped_data_file():
    assert (ROOT / "examples" / "paper_t1_t10.toml").read_text(encoding="utf-8") == paper_schedule_config()


def test_only_the_rates_differ_from_the_physical_example():
    strip = lambda c: {**c, "driver": {**c["driver"], "states": [{k: v for k, v in s.items() if k != "rate_m_s2"} for s in c["driver"]["states"]]}}  # noqa: E731
    assert strip(PAPER) == strip(PHYSICAL)
    assert set(_rates(PAPER)) == set(RATED)


def test_shipped_rates_are_the_inference_rounded():
    inferred = infer_state_rates(example_config())
    assert inferred["state"].to_list() == list(RATED)
    shipped = _rates(PAPER)
    for row in inferred.iter_rows(named=True):
        assert shipped[row["state"]] == pytest.approx(row["rate_m_s2"], abs=5e-4)


def test_inversion_matches_the_closed_form_without_resistance_or_auxiliaries():
    # Davis = 0, P_aux = 0: mean I = mγ a v̄ / (η U), so a = I η U / (mγ v̄).
    text = example_config()
    for key in ("davis_a_kn", "davis_b_kn_per_kmh", "davis_c_kn_per_kmh2", "auxiliary_power_w"):
        text = re.sub(rf"^{key} = [^\n]*", f"{key} = 0.0", text, flags=re.M)
    rates = infer_state_rates(text).filter(pl.col("state") == "T5").row(0, named=True)
    v_mean = 0.5 * (89.0 + 178.0) / 3.6
    m_eff = 977300.0 * 1.06
    assert rates["rate_m_s2"] == pytest.approx(303.21 * 0.87 * 27.5e3 / (m_eff * v_mean), rel=1e-9)


@pytest.fixture(scope="module")
def paper_run():
    return run_grid(paper_schedule_config())


def test_paper_schedule_reproduces_table_6_currents(paper_run):
    states = paper_run.states
    ours = dict(zip(states["name"], states["mean_current_a"]))
    report = pl.DataFrame(
        {
            "state": list(TABLE_6),
            "paper_current_a": [TABLE_6[s][0] for s in TABLE_6],
            "ours_a": [ours[s] for s in TABLE_6],
        }
    ).with_columns((100 * (pl.col("ours_a") / pl.col("paper_current_a") - 1)).alias("difference_pct"))
    print(report)
    for s in RATED:
        assert ours[s] == pytest.approx(TABLE_6[s][0], rel=BALANCE_TOLERANCE), s
    # The cruise states follow from the sourced running resistance, not from a rate: T2, T4, T8
    # agree within 10 % (docs/grid.md); T6 (178 km/h) and T10 (standstill) are the known
    # differences — the sourced Davis resistance and our 0.9 MW auxiliary load.
    for s in ("T2", "T4", "T8"):
        assert ours[s] == pytest.approx(TABLE_6[s][0], rel=0.10), s
    aux_a = 0.9e6 / np.mean(paper_run.series.filter(pl.col("state") == "T10")["voltage_rms_v"].to_numpy())
    assert ours["T10"] == pytest.approx(aux_a, rel=0.01)
    assert ours["T6"] > 1.2 * TABLE_6["T6"][0]
