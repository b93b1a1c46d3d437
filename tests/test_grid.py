"""The vehicle–grid model from Python: tables, resampling, errors, CLI and Figure 17."""

from __future__ import annotations

import json

import numpy as np
import polars as pl
import pytest
from click.testing import CliRunner

import pcspark
from pcspark.cli import main
from pcspark.errors import ConfigError, ParameterError
from pcspark.grid import example_config, run_grid, validate_config
from pcspark.study.paper import PAPER_STATE_CURRENTS_A

SHORT_SCHEDULE = """
[[driver.states]]
name = "A"
kind = "accelerate"
target_speed_kmh = 30.0
rate_m_s2 = 0.38

[[driver.states]]
name = "C"
kind = "cruise"
target_speed_kmh = 30.0
duration_s = 2.0

[[driver.states]]
name = "B"
kind = "brake"
target_speed_kmh = 0.0
rate_m_s2 = 0.5

[[driver.states]]
name = "S"
kind = "stand"
target_speed_kmh = 0.0
duration_s = 1.0
"""


def short_config() -> str:
    head = example_config().split("[[driver.states]]")[0]
    return head + SHORT_SCHEDULE


@pytest.fixture(scope="module")
def full_run():
    return run_grid()


def test_series_and_states_tables(full_run):
    s = full_run.series
    assert s.columns == [
        "time_s", "current_a", "current_rms_a", "voltage_v", "voltage_rms_v", "power_w",
        "speed_m_s", "position_m", "dc_link_v", "tractive_force_n", "state",
    ]
    assert s["time_s"].is_sorted()
    assert full_run.states["name"].to_list() == list(PAPER_STATE_CURRENTS_A)
    assert abs(full_run.states["duration_s"].sum() - full_run.simulated_s) < 1e-6
    assert full_run.energy_balance_rel_error < 1e-6
    assert all(np.isfinite(s[c].to_numpy()).all() for c in s.columns if c != "state")
    # Pantograph voltage inside the EN 50163 band of a 25 kV system (19–29 kV) throughout.
    assert 19e3 < s["voltage_rms_v"].min() and s["voltage_rms_v"].max() < 29e3


def test_paper_trends_hold(full_run):
    # Paper section 4.2: currents in acceleration and braking exceed those at uniform speed,
    # and the cruise current grows with speed (89 < 105 < 119 < 178 km/h).
    m = dict(zip(full_run.states["name"], full_run.states["mean_current_a"]))
    assert min(m[k] for k in ("T1", "T3", "T5", "T7", "T9")) > max(m[k] for k in ("T2", "T4", "T6", "T8"))
    assert m["T4"] < m["T8"] < m["T2"] < m["T6"]
    p = dict(zip(full_run.states["name"], full_run.states["mean_power_w"]))
    assert p["T3"] < 0 and p["T7"] < 0 and p["T9"] < 0 and p["T10"] > 0


def test_current_resampling_feeds_the_spark_kernel(full_run):
    t = np.linspace(10.0, 11.0, 1001)
    rms = full_run.current_at(t)
    mag = full_run.current_at(t, kind="abs")
    inst = full_run.current_at(t, kind="instantaneous")
    assert (rms >= 0).all() and (mag >= 0).all() and (inst < 0).any()
    np.testing.assert_allclose(mag, np.abs(inst))
    # Over whole cycles the RMS of the waveform equals the envelope (to interpolation error).
    assert abs(np.sqrt(np.mean(inst[:-1] ** 2)) - rms.mean()) < 0.02 * rms.mean()
    force = np.full(t.size, 120.0)
    r = pcspark.spark_rate(force, rms, repetitions=2, seed=1)
    assert 0.0 <= r.eta <= 1.0
    with pytest.raises(ParameterError, match="outside the run"):
        full_run.current_at([1e6])
    with pytest.raises(ParameterError, match="kind"):
        full_run.current_at(t, kind="peak")


def test_bad_configuration_is_reported_before_the_run():
    with pytest.raises(ConfigError, match="motor.stator_resistanse_ohm"):
        validate_config(example_config().replace("[motor]\n", "[motor]\nstator_resistanse_ohm = 1\n"))
    with pytest.raises(ParameterError, match="network.source_reactance_ohm"):
        run_grid(example_config().replace("source_reactance_ohm = 2.0", "source_reactance_ohm = -2.0"))
    with pytest.raises(ConfigError, match="cannot read"):
        run_grid("no/such/config.toml")
    with pytest.raises(ParameterError, match="vehicle.max_traction_power_w"):
        run_grid(example_config().replace("max_traction_power_w = 18.4e6", "max_traction_power_w = 0.0"))


def test_cli_json_parquet_and_figure(tmp_path):
    cfg = tmp_path / "short.toml"
    cfg.write_text(short_config(), encoding="utf-8")
    out, png = tmp_path / "run.parquet", tmp_path / "fig17.png"
    result = CliRunner().invoke(main, ["grid", str(cfg), "--json", "--out", str(out), "--plot", str(png)])
    assert result.exit_code == 0, result.output
    doc = json.loads(result.output)
    assert set(doc) == {"states", "simulated_s", "wall_s", "energy_balance_rel_error"}
    assert [s["name"] for s in doc["states"]] == ["A", "C", "B", "S"]
    assert all(set(s) == {"name", "mean_current_a", "mean_power_w", "duration_s"} for s in doc["states"])
    assert doc["states"][2]["mean_power_w"] < 0 < doc["states"][0]["mean_power_w"]
    assert pl.read_parquet(out).height > 0 and png.stat().st_size > 10_000
    text = CliRunner().invoke(main, ["grid", str(cfg)])
    assert text.exit_code == 0 and "real time" in text.output


def test_cli_error_is_one_line(tmp_path):
    cfg = tmp_path / "bad.toml"
    cfg.write_text(short_config().replace("jerk_m_s3 = 0.5", "jerk_m_s3 = 0.5\nspeed = 3"), encoding="utf-8")
    result = CliRunner().invoke(main, ["grid", str(cfg)])
    assert result.exit_code == 2
    assert "driver.speed" in result.output
