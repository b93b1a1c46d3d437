"""Python face of the pantograph–catenary dynamics: API, DataFrames, errors, CLI."""

from __future__ import annotations

import json

import numpy as np
import polars as pl
import pytest
from click.testing import CliRunner

import pcspark
from pcspark import dynamics
from pcspark.dynamics import tomllib
from pcspark.cli import main

#: Coarse but stable numerics for quick tests (the shipped examples use 0.25 m / 0.5 ms).
QUICK = {
    "catenary": {"spans": 5},
    "simulation": {"element_length_m": 1.0, "dt_s": 2e-3, "evaluation_first_span": 2, "evaluation_spans": 1},
}


@pytest.fixture(scope="module")
def quick_run():
    calls = []
    res = pcspark.simulate("en50318_2018", 300.0, overrides=QUICK, progress=lambda d, t: calls.append((d, t)))
    return res, calls


def test_examples_are_shipped():
    assert {"en50318_2002", "en50318_2018", "beijing_shanghai_350"} <= set(dynamics.example_names())


def test_simulate_returns_tidy_dataframes(quick_run):
    res, calls = quick_run
    c = res.contact_total
    assert c.columns == ["time_s", "pantograph", "x_m", "force_n", "head_displacement_m", "gap_m", "in_window"]
    assert res.contact.columns == ["time_s", "pantograph", "wire", "x_m", "force_n", "head_displacement_m", "gap_m", "in_window"]
    assert c.schema["force_n"] == pl.Float64
    f = c["force_n"].to_numpy()
    assert np.all(np.isfinite(f)) and np.all(f >= 0.0)
    # The gap is the penalty contact's: F = k·max(0, −gap) with the file's contact stiffness.
    k = tomllib.loads(dynamics.config_text("en50318_2018"))["contact"]["stiffness_n_m"]
    np.testing.assert_allclose(f, k * np.maximum(0.0, -c["gap_m"].to_numpy()), rtol=1e-9, atol=1e-9)
    assert res.supports.columns == ["time_s", "support_x_m", "uplift_m"]
    assert res.supports["support_x_m"].n_unique() == 4  # intermediate supports of 5 spans
    d = res.droppers
    assert d.height == 5 * 9 and {"length_m", "min_force_n", "slackened"} <= set(d.columns)
    assert set(res.stats[0]) == set(dynamics.STAT_KEYS)
    assert res.info["dofs"] > 1000 and res.info["dt_s"] == 2e-3
    # Progress: increasing simulated time, ending at the total.
    assert len(calls) > 3 and calls[-1][0] == pytest.approx(calls[-1][1])
    assert all(b[0] >= a[0] for a, b in zip(calls, calls[1:]))
    # Statistics consistent with the Fm ± 3σ definition.
    s = res.stats[0]
    assert s["stat_max_n"] == pytest.approx(s["mean_n"] + 3 * s["std_n"])


def test_same_input_same_bits(quick_run):
    res, _ = quick_run
    again = pcspark.simulate("en50318_2018", 300.0, overrides=QUICK)
    assert res.contact["force_n"].to_numpy().tobytes() == again.contact["force_n"].to_numpy().tobytes()


def test_static_analysis_reproduces_the_hand_calculation():
    st = pcspark.static_analysis("en50318_2018", overrides={"simulation": {"element_length_m": 0.5}})
    span9 = st.droppers.filter(pl.col("span") == 9)["length_m"].to_numpy()
    # reference notes §4.6 hand calculation
    np.testing.assert_allclose(span9[:5], [1.025, 0.904, 0.818, 0.766, 0.749], atol=3e-3)
    e = st.elasticity["elasticity_mm_n"].to_numpy()
    assert np.all(e > 0) and e.argmax() not in (0, e.size - 1)  # softest inside the span


def test_unknown_key_is_a_config_error_with_its_path():
    text = dynamics.example_config("en50318_2018").replace("[contact]", "[contact]\nstifness_n_m = 1.0")
    with pytest.raises(pcspark.ConfigError, match=r"contact\.stifness_n_m"):
        pcspark.simulate(text, 300.0)


def test_speed_above_wave_speed_is_a_parameter_error():
    with pytest.raises(pcspark.ParameterError, match="speed_kmh"):
        pcspark.simulate("en50318_2018", 470.0, overrides=QUICK)


def test_dropper_outside_span_is_rejected():
    with pytest.raises(pcspark.ParameterError, match=r"positions_m\[1\] = 60 m is out of range: allowed \(4.5, 55\) m"):
        pcspark.simulate("en50318_2018", 300.0, overrides={"catenary": {"droppers": {"positions_m": [4.5, 60.0]}}})


def test_mapping_config_round_trips_through_toml():
    data = tomllib.loads(dynamics.example_config("en50318_2002"))
    text = dynamics.config_text(data)
    assert tomllib.loads(text) == data


def test_check_ranges():
    ranges = dynamics.EN50318_2002_RANGES[250.0]
    ok = {k: (lo + hi) / 2 for k, (lo, hi) in ranges.items()}
    assert all(dynamics.check_ranges(ok, ranges).values())
    bad = dict(ok, std_n=31.06)
    assert dynamics.check_ranges(bad, ranges)["std_n"] is False


def test_cli_simulate_writes_parquet_json_and_plots(tmp_path):
    cfg = tmp_path / "quick.toml"
    cfg.write_text(dynamics.config_text("en50318_2018", QUICK))
    out = tmp_path / "run.parquet"
    r = CliRunner().invoke(
        main, ["simulate", str(cfg), "--speed-kmh", "275", "--out", str(out), "--json", "--quiet", "--plot", str(tmp_path / "fig")]
    )
    assert r.exit_code == 0, r.output
    payload = json.loads(r.stdout)
    assert payload["runs"][0]["speed_kmh"] == 275.0
    assert pl.read_parquet(out).height > 100
    assert len(list((tmp_path / "fig").glob("*.png"))) == 5


def test_cli_validate_2002_reports_ranges_and_exit_code(monkeypatch):
    # The real 2002 model with coarse numerics (h = 1 m, Δt = 2 ms) to keep the test short; the
    # command's exit code must be non-zero exactly when a statistic is out of its range.
    real = dynamics.config_text
    coarse = {"simulation": {"element_length_m": 1.0, "dt_s": 2e-3}}
    monkeypatch.setattr(dynamics, "config_text", lambda name, o=None: real(name, {**coarse, **(o or {})}))
    r = CliRunner().invoke(main, ["validate", "en50318", "--edition", "2002", "--json", "--quiet"])
    payload = json.loads(r.stdout)
    assert payload["edition"] == "2002" and [x["speed_kmh"] for x in payload["runs"]] == [250.0, 300.0]
    run = payload["runs"][0]
    assert set(run["stats"]) == set(dynamics.STAT_KEYS) and set(run["ranges"]) <= set(run["stats"])
    assert {"wall_s", "simulated_s", "dofs", "dt_s", "pantographs", "pantograph", "steps", "iterations_per_step", "converged_steps", "iterated_bar_steps"} <= set(run)
    assert run["steps"] == round(run["simulated_s"] / run["dt_s"]) and run["iterations_per_step"] >= 1.0
    failed = any(not all(x["pass"].values()) for x in payload["runs"])
    assert r.exit_code == (1 if failed else 0)


def test_cli_validate_2018_runs_single_and_double_and_reports_static(monkeypatch):
    real = dynamics.config_text
    coarse = {"simulation": {"element_length_m": 1.0, "dt_s": 2e-3}}
    monkeypatch.setattr(dynamics, "config_text", lambda name, o=None: real(name, {**coarse, **(o or {})}))
    r = CliRunner().invoke(main, ["validate", "en50318", "--edition", "2018", "--json", "--quiet"])
    assert r.exit_code == 0, r.output
    payload = json.loads(r.stdout)
    runs = payload["runs"]
    assert [(x["speed_kmh"], x["pantographs"], x["pantograph"]) for x in runs] == [
        (275.0, 1, "leading"),
        (320.0, 1, "leading"),
        (275.0, 2, "leading"),
        (275.0, 2, "trailing"),
        (320.0, 2, "leading"),
        (320.0, 2, "trailing"),
    ]
    assert all("ranges" not in x for x in runs)
    # Uplift 0.00097 v² + 70 N: F_m within 5 % of it.
    for x in runs:
        f = 0.00097 * x["speed_kmh"] ** 2 + 70.0
        assert abs(x["stats"]["mean_n"] / f - 1.0) < 0.05
    st = payload["static"]
    np.testing.assert_allclose(st["dropper_lengths_m"], st["nominal_dropper_lengths_m"], atol=0.015)
