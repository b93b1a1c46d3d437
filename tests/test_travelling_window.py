"""The travelling window from Python and the CLI: the 5 km example's file, a windowed run of the
overlap line through its hand-over with both wires' records, in wind, and the window's errors."""

import json
import subprocess
import sys

import numpy as np
import polars as pl
import pytest

import pcspark
from pcspark import dynamics
from pcspark.errors import ConfigError, ParameterError
from pcspark.wind import wind_overrides

COARSE = {"element_length_m": 1.0, "dt_s": 2e-3, "vertical_plane": True}
#: The overlap line through its overlap (495–660 m), windows of 2 recorded spans.
WINDOWED = {"simulation": {**COARSE, "start_m": 275.0, "end_m": 880.0, "travelling_window": {"spans": 2, "run_in_spans": 2, "run_out_spans": 2}}}


@pytest.fixture(scope="module")
def runs():
    whole = pcspark.simulate("line_overlap", 300.0, overrides={"simulation": {k: v for k, v in WINDOWED["simulation"].items() if k != "travelling_window"}})
    return whole, pcspark.simulate("line_overlap", 300.0, overrides=WINDOWED)


def test_a_windowed_run_joins_the_windows_on_the_whole_runs_time_grid(runs):
    whole, windowed = runs
    assert windowed.info["windows"] > 3 and whole.info["windows"] == 1
    assert windowed.info["dofs"] < whole.info["dofs"]
    t, tw = whole.contact_total["time_s"].to_numpy(), windowed.contact_total["time_s"].to_numpy()
    assert t.size == tw.size and np.abs(t - tw).max() < 1e-9
    # Both wires carry force through the hand-over span in the windowed run too.
    hand_over = windowed.contact.filter((pl.col("x_m") > 550.0) & (pl.col("x_m") < 605.0))
    assert sorted(hand_over.filter(pl.col("force_n") > 0.0)["wire"].unique().to_list()) == [0, 1]
    # The summed force is the sum of the wires' rows.
    sums = windowed.contact.group_by("time_s").agg(pl.col("force_n").sum()).sort("time_s")["force_n"].to_numpy()
    assert np.allclose(sums, windowed.contact_total["force_n"].to_numpy(), atol=1e-9)
    # Every dropper once, each support's uplift per step.
    assert windowed.droppers.height == whole.droppers.height
    assert windowed.supports.group_by("support_x_m").len()["len"].unique().to_list() == [tw.size]


def test_the_5km_example_is_a_windowed_line_of_four_sections():
    data = dynamics.tomllib.loads(dynamics.config_text("line_5km"))
    assert len(data["line"]["section"]) == 3 and data["simulation"]["travelling_window"]["spans"] == 8
    geometry = dynamics.line_geometry("line_5km")
    assert geometry.supports["x_m"].max() == pytest.approx(5150.0)


def test_the_5km_example_runs_from_the_cli_over_its_first_overlap(tmp_path):
    path = tmp_path / "line.toml"
    path.write_text(dynamics.config_text("line_5km", {"simulation": {**COARSE, "end_m": 1500.0, "evaluation_spans": 26}}))
    out = subprocess.run(
        [sys.executable, "-m", "pcspark", "simulate", str(path), "--speed-kmh", "300", "--json", "--quiet"],
        capture_output=True, text=True, check=True,
    )
    run = json.loads(out.stdout)["runs"][0]
    assert run["stats"]["mean_n"] > 0.0


@pytest.mark.parametrize(
    "window, message",
    [
        ({"spans": 0}, r"simulation\.travelling_window\.spans"),
        ({"run_in_spans": 0}, r"simulation\.travelling_window\.run_in_spans"),
        ({"spans": 2, "extra": 1}, r"extra"),
    ],
)
def test_bad_windows_name_their_key(window, message):
    with pytest.raises((ConfigError, ParameterError), match=message):
        pcspark.simulate("en50318_2002", 300.0, overrides={"simulation": {**COARSE, "travelling_window": window}})


def test_a_windowed_line_of_two_sections_runs_in_wind(runs):
    _, calm = runs
    windy = pcspark.simulate("line_overlap", 300.0, overrides={**WINDOWED, **wind_overrides("W3", seed=1)})
    assert windy.info["windows"] == calm.info["windows"]
    f, f_calm = windy.contact_total["force_n"].to_numpy(), calm.contact_total["force_n"].to_numpy()
    assert f.shape == f_calm.shape and np.isfinite(f).all()
    assert np.abs(f - f_calm).max() > 1.0
