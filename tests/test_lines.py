"""Lines through the API and the CLI: spans of their own (`[[catenary.span]]`), a line of two
tension sections with an overlap (`examples/line_overlap.toml`), the per-wire contact table and
its sum, the current divided between the contact points, and the errors of bad line files."""

import json
import re
import subprocess
import sys

import numpy as np
import pcspark
import polars as pl
import pytest
from pcspark import dynamics
from pcspark.errors import ConfigError
from pcspark.spark import contact_resistance, split_current

QUICK = {"simulation": {"element_length_m": 1.0, "dt_s": 2e-3}}
SHORT = {"catenary": {"spans": 6}, "simulation": {**QUICK["simulation"], "evaluation_first_span": 2, "evaluation_spans": 1}}
# The overlap (495–660 m) and a span and a half either side.
OVERLAP = {"simulation": {**QUICK["simulation"], "start_m": 385.0, "end_m": 715.0}}


def _written_out(text: str, spans: int) -> str:
    """The 2018 catenary text with its equal spans given one by one as ``[[catenary.span]]``."""
    text = re.sub(r"\nspans = .*\n", "\n", text)
    text = re.sub(r"\nspan_length_m = .*\n", "\nspan = [" + ", ".join(["{ length_m = 55.0 }"] * spans) + "]\n", text)
    return text


def test_equal_spans_written_out_run_exactly_as_the_plain_catenary():
    base = dynamics.config_text("en50318_2018", SHORT)
    out = _written_out(base, 6)
    assert "span = [" in out and "\nspans =" not in out
    a, b = pcspark.simulate(base, 300.0), pcspark.simulate(out, 300.0)
    assert a.contact_total["force_n"].to_numpy().tobytes() == b.contact_total["force_n"].to_numpy().tobytes()
    assert a.stats == b.stats


def test_a_single_wire_has_one_contact_row_per_step_and_its_total_is_the_same():
    r = pcspark.simulate("en50318_2018", 300.0, overrides=SHORT)
    assert r.contact.columns == ["time_s", "pantograph", "wire", "x_m", "force_n", "head_displacement_m", "gap_m", "in_window"]
    assert (r.contact["wire"] == 0).all()
    assert r.contact.drop("wire").equals(r.contact_total)
    np.testing.assert_array_equal(r.wire_forces(0)[0], r.contact_total["force_n"].to_numpy())


@pytest.fixture(scope="module")
def overlap_run():
    return pcspark.simulate("line_overlap", 300.0, overrides=OVERLAP)


def test_through_the_overlap_both_wires_carry_force_and_the_total_is_their_sum(overlap_run):
    r = overlap_run
    c = r.contact
    hand_over = c.filter(pl.col("x_m").is_between(550.0, 605.0))
    for wire in (0, 1):
        assert hand_over.filter(pl.col("wire") == wire)["force_n"].mean() > 20.0
    # Before section B's anchor only wire 0 is in reach, after section A's only wire 1.
    assert set(c.filter(pl.col("x_m") < 495.0)["wire"].unique()) == {0}
    assert set(c.filter(pl.col("x_m") > 660.0)["wire"].unique()) == {1}
    summed = c.group_by("time_s").agg(pl.col("force_n").sum()).sort("time_s")
    np.testing.assert_allclose(summed["force_n"].to_numpy(), r.contact_total["force_n"].to_numpy(), rtol=0, atol=1e-9)
    f = r.wire_forces(0)
    assert f.shape == (2, r.contact_total.height)
    np.testing.assert_allclose(f.sum(axis=0), r.contact_total["force_n"].to_numpy(), rtol=0, atol=1e-9)
    assert r.stats[0]["mean_n"] > 0.0 and set(r.droppers["section"].unique()) == {0, 1}


def test_the_current_divides_by_the_contact_resistances(overlap_run):
    f = overlap_run.wire_forces(0)
    material = dict(hardness_pa=1.0e9, rho_strip_ohm_m=3.0e-5, rho_wire_ohm_m=1.8e-8)
    i = split_current(f, 300.0, **material)
    touching = (f > 0).any(axis=0)
    np.testing.assert_allclose(i.sum(axis=0)[touching], 300.0, rtol=1e-12)
    assert (i[:, ~touching] == 0).all()
    both = (f > 0).all(axis=0)
    assert both.any()
    # Parallel paths: I₀/I₁ = R₁/R₀.
    k = np.flatnonzero(both)[0]
    r = contact_resistance(f[:, k], 11.5, material["hardness_pa"], material["rho_strip_ohm_m"], material["rho_wire_ohm_m"])
    assert i[0, k] / i[1, k] == pytest.approx(r[1] / r[0], rel=1e-12)


def test_the_line_geometry_lists_every_support_once():
    g = dynamics.line_geometry("line_overlap")
    x = g.supports["x_m"].to_numpy()
    np.testing.assert_allclose(x, 55.0 * np.arange(22))
    assert g.window_m == (440.0, 715.0)
    assert set(g.droppers["span"].to_list()) == set(range(21))


def test_the_overlap_example_runs_from_the_cli(tmp_path):
    path = tmp_path / "line.toml"
    path.write_text(dynamics.config_text("line_overlap", OVERLAP))
    out = subprocess.run(
        [sys.executable, "-m", "pcspark", "simulate", str(path), "--speed-kmh", "300", "--json", "--quiet", "--out", str(tmp_path / "c.parquet")],
        capture_output=True, text=True, check=True,
    )
    runs = json.loads(out.stdout)["runs"]
    assert runs[0]["stats"]["mean_n"] > 0.0
    wires = pl.read_parquet(tmp_path / "c.parquet")["wire"].unique().to_list()
    assert sorted(wires) == [0, 1]
    assert (tmp_path / "c_total.parquet").exists()


@pytest.mark.parametrize(
    "change, path",
    [
        ({"start_m": 500.0}, r"line\.section\[0\]\.start_m"),
        ({"start_m": 605.0}, r"line\.section\[0\]\.start_m"),
        ({"contact_wire": {"tension_n": -1.0}}, r"line\.section\[0\]\.contact_wire\.tension_n"),
        ({"span_length_m": 56.0}, r"line\.section\[0\]\.span_length_m"),
        ({"spans": 2}, r"line\.section\[0\]\.spans"),
        ({"damping": {"alpha_1_s": 0.5}}, r"line\.section\[0\]\.damping"),
    ],
)
def test_bad_line_files_name_their_key_path(change, path):
    import tomllib

    data = tomllib.loads(dynamics.config_text("line_overlap"))
    data["line"]["section"][0] = dynamics._merged(data["line"]["section"][0], change)
    with pytest.raises((ConfigError, ValueError), match=path):
        pcspark.static_analysis(dynamics.to_toml(data))
