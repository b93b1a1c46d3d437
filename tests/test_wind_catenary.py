"""Wind on the catenary through the Python API and the CLI. Short, coarse catenaries
(5 spans, h = 1 m, Δt = 2 ms): each run takes well under a second."""

import json

import numpy as np
import polars as pl
import pytest
from click.testing import CliRunner

import pcspark
from pcspark import ConfigError, ParameterError
from pcspark.cli import main
from pcspark.wind import TABLE_4, WindConditions, wind_overrides

COARSE = {
    "catenary": {"spans": 5},
    "simulation": {"element_length_m": 1.0, "dt_s": 0.002, "evaluation_first_span": 2, "evaluation_spans": 1},
}


def coarse(extra=None):
    out = {k: dict(v) for k, v in COARSE.items()}
    for k, v in (extra or {}).items():
        out.setdefault(k, {}).update(v)
    return out


def test_wind_overrides_names_table_4_and_any_condition():
    o = wind_overrides("W3", seed=4)
    assert o["wind"]["speed_m_s"] == TABLE_4["W3"].speed_m_s == 20.0
    assert o["wind"]["attack_angle_deg"] == 60.0 and o["wind"]["seed"] == 4
    o = wind_overrides(WindConditions(12.0, -10.0), point_spacing_m=2.0)
    assert o["wind"]["speed_m_s"] == 12.0 and o["wind"]["point_spacing_m"] == 2.0
    with pytest.raises(ParameterError, match="W7"):
        wind_overrides("W7")


def test_windy_run_reports_blow_off_and_lateral_contact_position():
    calm = pcspark.simulate("en50318_2002", 300.0, overrides=coarse())
    r = pcspark.simulate("en50318_2002", 300.0, overrides=coarse(wind_overrides("W6", seed=1)))
    assert calm.wind is None and r.wind is not None
    # Existing outputs keep their shape.
    assert r.contact.columns == calm.contact.columns and r.stats[0].keys() == calm.stats[0].keys()
    d = r.wind.displacements
    assert d["location"].to_list() == ["support", "mid-span", "support"]
    mid = d.filter(d["location"] == "mid-span").row(0, named=True)
    sup = d.filter(d["location"] == "support").row(0, named=True)
    # Steady blow-off of a 60 m span under 30 m/s at 60°: horizontal component of the drag
    # ½ρ(U cos θ)… the run's mean must be of order q L²/8T (≈ 0.1 m) and far above the
    # laterally held support.
    assert 0.02 < mid["mean_lateral_m"] < 0.3 and abs(sup["mean_lateral_m"]) < 1e-9
    assert mid["rms_lateral_m"] > 0
    lat = r.wind.contact_lateral
    assert lat.columns == ["time_s", "pantograph", "x_m", "lateral_m"] and lat.height == r.contact.height
    assert r.stats[0]["std_n"] != calm.stats[0]["std_n"]


def test_windowed_run_reports_the_wind_of_the_line():
    """A run window after window reports the same wind outputs as one model: every monitored
    point of the line's evaluation window, from the window modelling it at each step; in steady
    wind the mid-span blow-off is quasi-static, so it matches one model's."""
    ov = coarse(wind_overrides("W6", seed=1))
    ov["wind"]["turbulence"] = "none"
    ov["catenary"]["spans"] = 14
    ov["simulation"].update(evaluation_spans=10)
    one = pcspark.simulate("en50318_2002", 300.0, overrides=ov)
    ov["simulation"]["travelling_window"] = {"spans": 3, "run_in_spans": 3, "run_out_spans": 3}
    win = pcspark.simulate("en50318_2002", 300.0, overrides=ov)
    assert win.info["windows"] > 1 and win.wind is not None
    assert win.wind.info == one.wind.info
    a, b = one.wind.displacements, win.wind.displacements
    assert b["x_m"].to_list() == a["x_m"].to_list() and b["location"].to_list() == a["location"].to_list()
    assert all(b[c].is_finite().all() for c in b.columns if c.endswith("_m") and c != "x_m")
    mid = pl.col("location") == "mid-span"
    lateral = b.filter(mid)["mean_lateral_m"].to_numpy() / a.filter(mid)["mean_lateral_m"].to_numpy()
    assert np.all(np.abs(lateral - 1.0) < 0.03), lateral
    assert win.wind.contact_lateral.height == win.contact_total.height


def test_working_width_warning():
    ov = coarse(wind_overrides("W6"))
    ov["pantograph"] = {"working_width_m": 0.2}
    with pytest.warns(RuntimeWarning, match="working width"):
        r = pcspark.simulate("en50318_2002", 300.0, overrides=ov)
    assert r.wind.warnings and "dewirement" in r.wind.warnings[0]


def test_zero_wind_is_the_calm_run():
    calm = pcspark.simulate("en50318_2002", 300.0, overrides=coarse())
    zero = pcspark.simulate("en50318_2002", 300.0, overrides=coarse({"wind": {"speed_m_s": 0.0}}))
    assert calm.contact.equals(zero.contact)


@pytest.mark.parametrize(
    "table, words",
    [
        ({"speed_m_s": -1.0}, ["wind.speed_m_s", "-1", "[0, inf)", "m/s"]),
        ({"speed_m_s": 20.0, "attack_angle_deg": 120.0}, ["wind.attack_angle_deg", "120", "[-90, 90]", "deg"]),
        ({"speed_m_s": 20.0, "point_spacing_m": 100.0}, ["wind.point_spacing_m", "100", "60", "m"]),
        ({"speed_m_s": 20.0, "contact_wire": {"diameter_m": -0.01}}, ["wind.contact_wire.diameter_m", "-0.01", "m"]),
        (
            {"speed_m_s": 20.0, "contact_wire": {"diameter_m": 0.014, "drag_coefficients": [[10.0, 1.2], [0.0, 1.0]]}},
            ["wind.contact_wire.drag_coefficients[1][0]", "0", "increase", "deg"],
        ),
    ],
)
def test_bad_wind_input_names_key_value_range_unit(table, words):
    with pytest.raises((ParameterError, ConfigError)) as e:
        pcspark.simulate("en50318_2002", 300.0, overrides=coarse({"wind": table}))
    for w in words:
        assert w in str(e.value), str(e.value)


def test_cli_simulate_with_wind(tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text(pcspark.dynamics.config_text("en50318_2002", coarse()))
    run = CliRunner().invoke(main, ["simulate", str(cfg), "--speed-kmh", "300", "--wind", "W2", "--wind-seed", "2", "--quiet", "--json"])
    assert run.exit_code == 0, run.output
    payload = json.loads(run.output)
    assert payload["runs"][0]["wind"]["displacements"][1]["location"] == "mid-span"
    run = CliRunner().invoke(
        main, ["simulate", str(cfg), "--speed-kmh", "300", "--wind-speed-m-s", "15", "--wind-angle-deg", "30", "--quiet"]
    )
    assert run.exit_code == 0, run.output
    assert "lateral mean" in run.output
    run = CliRunner().invoke(main, ["simulate", str(cfg), "--speed-kmh", "300", "--wind", "W2", "--wind-speed-m-s", "3"])
    assert run.exit_code != 0
