"""Defects (`[[catenary.defects]]`) and a surveyed geometry (`[survey]`) through the API, the CLI
and the study's TOML writer: the shipped example with a missing dropper, the survey file's
heights equal to the same table given as ``irregularity.profile_m``, and the errors."""

import json
import subprocess
import sys

import numpy as np
import pcspark
import pytest
from pcspark import dynamics
from pcspark.errors import ConfigError

QUICK = {
    "catenary": {"spans": 5},
    "simulation": {"element_length_m": 1.0, "dt_s": 2e-3, "evaluation_first_span": 2, "evaluation_spans": 1},
}
MISSING = {"catenary": {"defects": [{"kind": "missing_dropper", "span": 2, "dropper": 4}]}}


def _quick(extra=None):
    return dynamics._merged(QUICK, extra or {})


def test_the_shipped_example_has_its_dropper_missing_and_runs():
    st = pcspark.static_analysis("en50318_2018_missing_dropper", overrides={"simulation": {"element_length_m": 0.5}})
    intact = pcspark.static_analysis("en50318_2018", overrides={"simulation": {"element_length_m": 0.5}})
    assert st.droppers.height == intact.droppers.height - 1
    assert not np.isclose(st.droppers["x_m"].to_numpy(), 9 * 55.0 + 27.5).any()
    # Spans 8 to 11 of the example, the window on the defective span 9.
    short = {
        "catenary": {"spans": 12},
        "simulation": {"element_length_m": 1.0, "dt_s": 2e-3, "evaluation_first_span": 9, "evaluation_spans": 1},
    }
    short["simulation"]["start_m"] = 8 * 55.0
    res = pcspark.simulate("en50318_2018_missing_dropper", 300.0, overrides=short)
    assert res.stats[0]["mean_n"] > 0.0


def test_a_missing_dropper_sags_the_wire_and_changes_the_contact_force():
    def profile(overrides):
        st = pcspark.static_analysis("en50318_2018", overrides=_quick(overrides))
        x, z = st.profile["x_m"].to_numpy(), st.profile["contact_z_m"].to_numpy()
        return float(np.interp(2 * 55.0 + 27.5, x, z))

    assert profile(MISSING) < profile({}) - 2e-3
    intact = pcspark.simulate("en50318_2018", 300.0, overrides=_quick())
    broken = pcspark.simulate("en50318_2018", 300.0, overrides=_quick(MISSING))
    assert not np.array_equal(intact.contact["force_n"].to_numpy(), broken.contact["force_n"].to_numpy())


def test_defects_survive_the_toml_writer_of_overrides():
    text = dynamics.config_text("en50318_2018_missing_dropper", {"simulation": {"dt_s": 1e-3}})
    data = dynamics.tomllib.loads(text)
    assert data["catenary"]["defects"] == [{"kind": "missing_dropper", "span": 9, "dropper": 4}]


def test_a_bad_defect_names_its_key_path():
    bad = {"catenary": {"defects": [{"kind": "missing_dropper", "span": 2, "dropper": 12}]}}
    with pytest.raises(ConfigError, match=r"catenary\.defects\[0\]\.dropper.*is 12.*9 droppers"):
        pcspark.simulate("en50318_2018", 300.0, overrides=_quick(bad))


def _survey_files(tmp_path, rows, extra=""):
    (tmp_path / "survey").mkdir()
    (tmp_path / "survey" / "car.csv").write_text(rows)
    cfg = tmp_path / "line.toml"
    cfg.write_text(dynamics.config_text("en50318_2018", QUICK) + f'\n{extra}\n[survey]\nfile = "survey/car.csv"\n')
    return cfg


ROWS = "x_m,height_m,stagger_m\n120.0,0.0,0.0\n130.0,-0.004,0.03\n140.0,0.0,0.0\n"


def test_a_survey_file_is_the_height_table_and_the_stagger_at_the_supports(tmp_path):
    cfg = _survey_files(tmp_path, ROWS)
    data = dynamics.tomllib.loads(dynamics.config_text(cfg))
    assert "survey" not in data
    assert data["irregularity"]["profile_m"] == [[120.0, 0.0], [130.0, -0.004], [140.0, 0.0]]
    assert data["catenary"]["stagger_profile_m"] == [[120.0, 0.0], [130.0, 0.03], [140.0, 0.0]]
    surveyed = pcspark.simulate(cfg, 300.0)
    table = {"irregularity": {"profile_m": [[120.0, 0.0], [130.0, -0.004], [140.0, 0.0]]}}
    same = pcspark.simulate("en50318_2018", 300.0, overrides=_quick(table))
    plain = pcspark.simulate("en50318_2018", 300.0, overrides=_quick())

    def force(r):
        return r.contact["force_n"].to_numpy()

    # The stagger deviation lies between supports 2 (110 m) and 3 (165 m), where it is zero.
    np.testing.assert_array_equal(force(surveyed), force(same))
    assert not np.array_equal(force(surveyed), force(plain))


def test_the_cli_runs_a_line_file_with_its_survey_beside_it(tmp_path):
    cfg = _survey_files(tmp_path, ROWS)
    args = [sys.executable, "-m", "pcspark", "simulate", str(cfg), "--speed-kmh", "300", "--json", "--quiet"]
    out = subprocess.run(args, capture_output=True, text=True, cwd="/", check=False)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)


@pytest.mark.parametrize(
    "rows, extra, message",
    [
        ("x_m,dz_m\n0,0\n1,0\n", "", r"missing column\(s\) height_m"),
        ("x_m,height_m\n10,0\n5,0\n", "", r"x_m must increase, row 1"),
        ("x_m,height_m\n10,0\n20,abc\n", "", r"must be numbers"),
        (ROWS, "[irregularity]\nprofile_m = [[0.0, 0.0], [1.0, 0.0]]", r"give one of them"),
    ],
)
def test_a_bad_survey_is_a_config_error_naming_it(tmp_path, rows, extra, message):
    cfg = _survey_files(tmp_path, rows, extra)
    with pytest.raises(ConfigError, match=message):
        dynamics.config_text(cfg)


def test_a_missing_survey_file_names_its_resolved_path(tmp_path):
    cfg = tmp_path / "line.toml"
    cfg.write_text(dynamics.config_text("en50318_2018", QUICK) + '\n[survey]\nfile = "nowhere.csv"\n')
    with pytest.raises(ConfigError, match=r"survey\.file = '.*nowhere\.csv' cannot be read"):
        pcspark.simulate(cfg, 300.0)


def test_the_spark_map_changes_where_the_dropper_is_missing():
    # Spans 8-11 of the example, window spans 9 (the dropper missing at 522.5 m) and 10 (intact
    # in both runs), 300 km/h, 600 A, vertical plane: η per 2.5 m along the window changes far
    # more in the defective span than in the intact one, and most near the dropper.
    short = {
        "catenary": {"spans": 12},
        "simulation": {"vertical_plane": True, "evaluation_first_span": 9, "evaluation_spans": 2},
    }
    short["simulation"] |= {"start_m": 8 * 55.0, "end_m": 11 * 55.0 + 20.0}
    edges = np.arange(495.0, 605.0 + 1e-9, 2.5)

    def eta_map(name):
        c = pcspark.simulate(name, 300.0, overrides=short).contact
        c = c.filter((c["x_m"] >= 495.0) & (c["x_m"] < 605.0))
        force, x = c["force_n"].to_numpy(), c["x_m"].to_numpy()
        r = pcspark.spark_rate(force, np.full(force.size, 600.0), repetitions=10, seed=1)
        sparks = sum(r.trace(k)["spark"].to_numpy().astype(float) for k in range(10))
        b = np.digitize(x, edges) - 1
        return np.bincount(b, weights=sparks, minlength=edges.size - 1) / (10 * np.bincount(b, minlength=edges.size - 1))

    change = np.abs(eta_map("en50318_2018_missing_dropper") - eta_map("en50318_2018"))
    defective, intact = change[:22].mean(), change[22:].mean()
    assert defective > 3.0 * intact, f"mean |Δη| per 2.5 m: span 9 {defective:.4f}, span 10 {intact:.4f}"
    assert abs(edges[np.argmax(change)] + 1.25 - 522.5) < 10.0, edges[np.argmax(change)]


def test_the_line_example_is_the_overlap_line_with_one_dropper_missing():
    coarse = {"simulation": {"element_length_m": 0.5}}
    line = pcspark.static_analysis("line_missing_dropper", overrides=coarse)
    overlap = pcspark.static_analysis("line_overlap", overrides=coarse)
    assert line.droppers.height == overlap.droppers.height - 1
    missing = set(overlap.droppers["x_m"].to_list()) - set(line.droppers["x_m"].to_list())
    assert missing == {467.5}


def test_on_the_line_the_missing_dropper_raises_the_local_rate():
    from pcspark.linemap import contact_points, line_map

    coarse = {"simulation": {"element_length_m": 1.0, "dt_s": 2e-3, "vertical_plane": True, "start_m": 330.0, "end_m": 550.0}}

    def local_eta(name):
        r = pcspark.simulate(name, 300.0, overrides=coarse)
        m = line_map(r, contact_points(r, 600.0, speed_kmh=300.0, repetitions=20, seed=1), bin_m=5.0)
        return m.bins.filter((m.bins["x_start_m"] <= 467.5) & (m.bins["x_end_m"] > 467.5))["eta"][0]

    assert local_eta("line_missing_dropper") > local_eta("line_overlap")
