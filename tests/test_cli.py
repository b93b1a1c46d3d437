"""The `pcspark` command line, run as a user would."""

import json
import subprocess
import sys

import numpy as np
import polars as pl
import pytest


def run(*args, ok=True):
    p = subprocess.run([sys.executable, "-m", "pcspark", *args], capture_output=True, text=True)
    if ok:
        assert p.returncode == 0, p.stderr
    return p


def test_voltage_margin_json():
    out = json.loads(run("voltage-margin", "--json").stdout)
    assert 20.5 < out["min_voltage_v"] < 21.5
    faster = json.loads(run("voltage-margin", "--speed-kmh", "400", "--contact-width-m", "0.02", "--json").stdout)
    assert faster["min_voltage_v"] < out["min_voltage_v"]


@pytest.fixture
def series_file(tmp_path):
    k = np.arange(5000)
    frame = pl.DataFrame({"time_s": k * 1e-3, "force_n": 90 + 70 * np.sin(k * 0.02), "current_a": np.full(k.size, 320.0)})
    csv, parquet = tmp_path / "s.csv", tmp_path / "s.parquet"
    frame.write_csv(csv)
    frame.write_parquet(parquet)
    return csv, parquet


def test_spark_rate_csv_and_parquet_agree(series_file, tmp_path):
    csv, parquet = series_file
    a = json.loads(run("spark-rate", "--input", str(csv), "--json", "--repetitions", "5").stdout)
    b = json.loads(run("spark-rate", "--input", str(parquet), "--json", "--repetitions", "5").stdout)
    assert a == b and 0 < a["eta"] < 1 and len(a["eta_ci"]) == 2
    png = tmp_path / "run.png"
    run("spark-rate", "--input", str(csv), "--plot", str(png))
    assert png.stat().st_size > 10_000


def test_voltage_margin_plot(tmp_path):
    png = tmp_path / "fig8.png"
    run("voltage-margin", "--plot", str(png))
    assert png.stat().st_size > 10_000


def test_errors_are_one_line_and_nonzero(tmp_path):
    p = run("spark-rate", "--input", str(tmp_path / "missing.csv"), ok=False)
    assert p.returncode != 0 and p.stderr.strip().count("\n") == 0 and "does not exist" in p.stderr
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,force_n,current_a\n0,1,-4\n")
    p = run("spark-rate", "--input", str(bad), ok=False)
    assert p.returncode != 0 and "current_a[0] = -4 A is out of range" in p.stderr


def test_materials_and_demo(tmp_path):
    out = json.loads(run("materials", "--json").stdout)
    assert any(w["name"] == "cumg0.5" for w in out["wires"])
    figure = tmp_path / "demo.png"
    demo = run("demo", "--plot", str(figure)).stdout
    assert "grid-series:T5" in demo and "nq_pct" in demo and figure.stat().st_size > 0
