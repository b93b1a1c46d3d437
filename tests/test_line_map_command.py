"""A line engineer's question in one command: ``pcspark line-map`` (the map, the worst places,
per km, the EN 50367 assessment), the study chain per contact point on a line with an overlap,
the evaluation window on a run's tables, inspection records read back onto the map."""

import json

import numpy as np
import polars as pl
import pytest
from click.testing import CliRunner

import pcspark
from pcspark.acceptance import AssessmentLimits
from pcspark.arc import combine_arcs
from pcspark.cli import main
from pcspark.cli.linemap import OUTPUTS
from pcspark.dynamics import low_pass
from pcspark.errors import ConfigError, ParameterError, ShapeError
from pcspark.linemap import contact_points, line_map, record_map, run_record
from pcspark.study.chain import run_case

NUMERICS = {"element_length_m": 1.0, "dt_s": 1e-3, "evaluation_first_span": 2, "evaluation_spans": 2}
SHORT = {"catenary": {"spans": 6}, "simulation": NUMERICS}
MISSING_X_M = 467.5  # examples/line_missing_dropper.toml: span 8, dropper 4 of section A


@pytest.fixture(scope="module")
def short_run():
    return pcspark.simulate("en50318_2018", 300.0, overrides=SHORT)


def test_in_window_marks_the_samples_of_the_en50318_statistics(short_run):
    r = short_run
    c = r.contact_total
    lo, hi = r.info["window_m"]
    x = c["x_m"].to_numpy()
    np.testing.assert_array_equal(c["in_window"].to_numpy(), (x >= lo) & (x <= hi))
    assert 0 < c["in_window"].sum() < c.height
    filtered = low_pass(c["force_n"].to_numpy(), 20.0, 1.0 / r.info["dt_s"])[c["in_window"].to_numpy()]
    assert filtered.mean() == pytest.approx(r.stats[0]["mean_n"], rel=1e-12)
    assert filtered.std() == pytest.approx(r.stats[0]["std_n"], rel=1e-10)
    assert r.contact.filter(pl.col("in_window")).height == c.filter(pl.col("in_window")).height


def test_line_map_command_writes_its_outputs_and_finds_the_missing_dropper(tmp_path):
    out = tmp_path / "map"
    res = CliRunner().invoke(main, ["line-map", "examples/line_missing_dropper.toml", "--speed-kmh", "300", "--current", "600", "--out", str(out), "--plot", "--json", "--quiet"])
    assert res.exit_code == 0, res.output
    assert sorted(p.name for p in out.iterdir()) == sorted([*OUTPUTS, "worst_wear.csv", "line_map.png", "wear_map.png"])
    payload = json.loads(res.stdout)
    top3 = payload["worst"][:3]
    assert any(w["x_start_m"] <= MISSING_X_M < w["x_end_m"] and "missing dropper" in w["what"] for w in top3)
    bins = pl.read_parquet(out / "line_map.parquet")
    assert {"in_window", "eta", "eta_share", "nq_pct", "friction_j_per_km", "joule_j_per_km", "arc_j_per_km"} <= set(bins.columns)
    by_wear = pl.read_csv(out / "worst_wear.csv")
    assert by_wear["arc_j_per_km"].to_list() == sorted(by_wear["arc_j_per_km"].to_list(), reverse=True)
    assert bins.filter(~pl.col("in_window")).height > 0  # run-in and run-out spans are on the map, flagged
    worst = pl.read_csv(out / "worst.csv")
    assert worst.height == 10 and worst["x_start_m"][0] == top3[0]["x_start_m"]
    table = pl.read_parquet(out / "assessment.parquet")
    assert set(table["criterion"]) == {a["criterion"] for a in payload["assessment"]}
    assert table.filter(pl.col("km").is_not_null())["km"].unique().sort().to_list() == [0]
    assert payload["window"]["eta"] == pytest.approx(pl.read_parquet(out / "per_km.parquet")["eta"][0], rel=0.5)


def test_line_map_command_refuses_missing_arguments_by_name(tmp_path):
    res = CliRunner().invoke(main, ["line-map", "examples/line_overlap.toml", "--out", str(tmp_path)])
    assert res.exit_code == 2 and "--speed-kmh and --current are required" in res.output
    res = CliRunner().invoke(main, ["line-map", "examples/line_overlap.toml", "--speed-kmh", "300", "--current", "grid:T99", "--out", str(tmp_path)])
    assert res.exit_code == 2 and "T99" in res.output
    assert not any(tmp_path.iterdir())


def test_a_record_of_a_run_read_back_gives_the_runs_map(short_run, tmp_path):
    r = short_run
    path = tmp_path / "record.csv"
    run_record(r, 600.0, window_only=False).write_csv(path)
    record = pcspark.read_record(path)
    assert record.columns == ["time_s", "x_m", "force_n", "current_a", "gap_m"]
    kwargs = {"repetitions": 40, "seed": 3}
    from_run = line_map(r, contact_points(r, 600.0, speed_kmh=300.0, **kwargs))
    from_record = record_map(record, speed_kmh=300.0, **kwargs)
    a, b = from_run.bins, from_record.bins
    assert a["x_start_m"].to_list() == b["x_start_m"].to_list() and a["steps"].to_list() == b["steps"].to_list()
    # The same force, current and seed: the sparks agree but for the force's text round trip.
    np.testing.assert_allclose(b["eta"].to_numpy(), a["eta"].to_numpy(), atol=1.0 / 40)
    total = lambda m: float(m.bins["eta_share"].sum())  # noqa: E731
    half_width = 3.0 * np.sqrt(total(from_run) / (r.steps.height * 40))
    assert abs(total(from_record) - total(from_run)) <= half_width


def _record_file(tmp_path, rows: str) -> str:
    path = tmp_path / "rec.csv"
    path.write_text("time_s,x_m,force_n\n" + rows)
    return str(path)


@pytest.mark.parametrize(
    "rows, message",
    [
        ("0.0,0,100\n0.001,0.1,100\n0.001,0.2,100\n", "column 'time_s' must increase strictly: row 3"),
        ("0.0,0,100\n0.002,0.1,100\n0.001,0.2,100\n", "column 'time_s' must increase strictly: row 3"),
        ("0.0,0,100\n0.001,0.1,nan\n0.002,0.2,100\n", "column 'force_n' row 2 = nan is not finite"),
        ("0.0,0,100\n0.001,0.1,100\n0.002,0.2,100\n0.010,0.3,100\n0.011,0.4,100\n", "column 'time_s' has a gap at row 4"),
        ("0.0,0,100\n0.001,abc,100\n", "column 'x_m' must be numeric"),
    ],
)
def test_bad_records_are_refused_naming_row_and_column(tmp_path, rows, message):
    with pytest.raises(ConfigError, match=message.replace("(", r"\(")):
        pcspark.read_record(_record_file(tmp_path, rows))


def test_a_record_missing_a_column_or_a_current_is_refused(tmp_path):
    path = tmp_path / "rec.csv"
    path.write_text("time_s,force_n\n0,100\n0.001,100\n")
    with pytest.raises(ConfigError, match="column 'x_m' is missing"):
        pcspark.read_record(path)
    record = pcspark.read_record(_record_file(tmp_path, "0.0,0,100\n0.001,0.1,100\n"))
    with pytest.raises(ParameterError, match="current_a is required"):
        record_map(record, speed_kmh=300.0)
    with pytest.raises(ShapeError, match="record must be a polars.DataFrame"):
        record_map("rec.csv", 300.0, speed_kmh=300.0)


def test_a_contact_loss_flag_zeroes_the_force(tmp_path):
    path = tmp_path / "rec.csv"
    path.write_text("time_s,x_m,force_n,contact_loss\n0,0,100,0\n0.001,0.1,100,1\n0.002,0.2,90,0\n")
    assert pcspark.read_record(path)["force_n"].to_list() == [100.0, 0.0, 90.0]


def test_assessment_of_the_2018_case_at_320_kmh_reports_its_own_statistics():
    r = pcspark.simulate("en50318_2018", 320.0)
    s = r.stats[0]
    t = pcspark.assessment(r, nq_pct=0.1)
    row = {c: t.row(i, named=True) for i, c in enumerate(t["criterion"])}
    fm = row["mean contact force F_m"]
    assert fm["value"] == s["mean_n"]
    assert (fm["limit_low"], fm["limit_high"]) == pytest.approx((0.00047 * 320**2 + 60.0, 0.00097 * 320**2 + 70.0))
    assert fm["verdict"] == ("pass" if fm["limit_low"] <= s["mean_n"] <= fm["limit_high"] else "fail")
    sigma = row["standard deviation σ"]
    assert sigma["value"] == s["std_n"] and sigma["limit_high"] == pytest.approx(0.3 * s["mean_n"])
    assert sigma["verdict"] == ("pass" if s["std_n"] <= 0.3 * s["mean_n"] else "fail")
    minimum = row["statistical minimum F_m - 3σ"]
    assert minimum["value"] == pytest.approx(s["stat_min_n"]) and minimum["verdict"] == ("pass" if s["stat_min_n"] > 0 else "fail")
    assert row["maximum contact force"]["value"] == s["max_n"] and row["maximum contact force"]["limit_high"] == 350.0
    assert row["percentage of arcing NQ (arcs >= 5 ms)"]["verdict"] == "pass"
    assert row["steady-arm uplift"]["value"] == s["uplift_support_max_mm"] and row["steady-arm uplift"]["verdict"] == "info"
    judged = pcspark.assessment(r, limits=AssessmentLimits(uplift_mm=40.0, mean_force_n=(100.0, 150.0)))
    row = {c: judged.row(i, named=True) for i, c in enumerate(judged["criterion"])}
    assert row["steady-arm uplift"]["verdict"] == ("pass" if s["uplift_support_max_mm"] <= 40.0 else "fail")
    assert row["mean contact force F_m"]["verdict"] == "fail" and row["mean contact force F_m"]["source"] == "user"
    assert row["percentage of arcing NQ (arcs >= 5 ms)"]["verdict"] == "info"


def test_the_map_assessment_equals_the_runs_statistics(short_run):
    r = short_run
    m = line_map(r, contact_points(r, 300.0, speed_kmh=300.0, repetitions=5, seed=1))
    t = pcspark.assessment(m, speed_kmh=300.0)
    s = r.stats[0]
    values = dict(zip(t["criterion"], t["value"]))
    assert values["mean contact force F_m"] == pytest.approx(s["mean_n"], rel=1e-12)
    assert values["standard deviation σ"] == pytest.approx(s["std_n"], rel=1e-10)
    assert values["maximum contact force"] == pytest.approx(s["max_n"], rel=1e-12)
    assert values["steady-arm uplift"] == pytest.approx(s["uplift_support_max_mm"], rel=1e-12)
    assert values["percentage of arcing NQ (arcs >= 5 ms)"] == pytest.approx(m.window_summary()["nq_pct"])
    per_km = pcspark.assessment(m, speed_kmh=300.0, per_km=True)
    assert per_km["km"].unique().to_list() == [0] and per_km.height == t.height


def test_assessment_refuses_what_it_cannot_judge(short_run):
    with pytest.raises(ParameterError, match="supply = 'dc9kv'"):
        pcspark.assessment(short_run, limits=AssessmentLimits(supply="dc9kv"))
    with pytest.raises(ParameterError, match="per_km = True needs a line map"):
        pcspark.assessment(short_run, per_km=True)
    with pytest.raises(ShapeError, match="source must be"):
        pcspark.assessment("run.parquet")
    with pytest.raises(ParameterError, match="std_ratio"):
        pcspark.assessment(short_run, limits=AssessmentLimits(std_ratio=-1.0))


@pytest.fixture(scope="module")
def overlap_case(tmp_path_factory):
    out = tmp_path_factory.mktemp("overlap")
    case = {"catenary": "examples/line_overlap.toml", "speed_kmh": 300.0, "current": 600.0, "repetitions": 20, "seed": 1, "line_map_bin_m": 55.0}
    row = run_case(case, cache_dir=out / "cache", line_maps_dir=out / "line_maps")
    maps = list((out / "line_maps").iterdir())
    return case, row, pl.read_parquet(maps[0]), out


def test_a_study_case_on_an_overlap_runs_per_contact_point_and_its_line_map_sums_to_its_eta(overlap_case):
    case, row, bins, _ = overlap_case
    assert row["contact_points"] == 2
    assert bins["eta_share"].sum() == pytest.approx(row["eta"], rel=1e-12)
    assert row["eta_ci_low"] <= row["eta"] <= row["eta_ci_high"]
    assert 0.0 <= row["expected_eta"] and row["nq_pct"] >= 0.0
    # Independently: the same run's points over its evaluation window (within Monte Carlo noise).
    r = pcspark.simulate(case["catenary"], 300.0, overrides={"irregularity": {"amplitude_m": 0.0, "wavelength_m": 55.0}})
    points = contact_points(r, 600.0, speed_kmh=300.0, window_only=True, repetitions=20, seed=2)
    assert abs(points.eta - row["eta"]) <= 4.0 * (row["eta_ci_high"] - row["eta_ci_low"])
    assert points.eta == pytest.approx(points.spark_counts().sum() / (points.steps * points.repetitions), rel=1e-12)


def test_the_summed_force_overstates_the_hand_over_span(overlap_case):
    """Each wire of the hand-over span carries part of the force and of the current: per
    contact point η there is lower than the kernel on the summed force with the whole current."""
    case, row, bins, out = overlap_case
    from pcspark.study.chain import cached_dynamics, with_defaults

    record = cached_dynamics(with_defaults(case), out / "cache")
    w = record.window(0)
    span = w.filter(pl.col("x_m").is_between(550.0, 605.0, closed="left"))
    whole = pcspark.spark_rate(span["force_n"].to_numpy(), np.full(span.height, 600.0), repetitions=20, seed=1)
    per_point = bins.filter(pl.col("x_start_m") == 550.0)["eta"][0]
    assert per_point < whole.eta


def test_one_wire_cases_keep_the_summed_route_to_the_bit(tmp_path):
    case = {"catenary": "en50318_2018", "speed_kmh": 300.0, "current": 300.0, "repetitions": 5, "seed": 4, "dynamics_overrides": SHORT}
    row = run_case(case, cache_dir=tmp_path)
    r = pcspark.simulate("en50318_2018", 300.0, overrides={**SHORT, "irregularity": {"amplitude_m": 0.0, "wavelength_m": 55.0}})
    lo, hi = r.info["window_m"]
    w = r.contact_total.filter((pl.col("x_m") >= lo) & (pl.col("x_m") < hi))
    spark = pcspark.spark_rate(w["force_n"].to_numpy(), np.full(w.height, 300.0), repetitions=5, seed=4)
    arcs = spark.arcs(dt_s=r.info["dt_s"], speed_kmh=300.0, gap_m=w["gap_m"].to_numpy(), position_m=w["x_m"].to_numpy(), start_s=float(w["time_s"][0]))
    assert row["contact_points"] == 1
    assert (row["eta"], row["eta_ci_low"], row["eta_ci_high"], row["expected_eta"]) == (spark.eta, *spark.eta_ci, spark.expected_eta)
    assert row["nq_pct"] == arcs.summary["nq_pct"] and row["arc_energy_j_per_km"] == arcs.summary["arc_energy_j_per_km"]


def test_arcs_of_several_points_combine_by_adding_up(short_run):
    r = short_run
    c = r.contact_total
    spark = pcspark.spark_rate(c["force_n"].to_numpy(), np.full(c.height, 600.0), repetitions=10, seed=1)
    a = spark.arcs(dt_s=r.info["dt_s"], speed_kmh=300.0, gap_m=c["gap_m"].to_numpy())
    assert combine_arcs([a]) is a
    two = combine_arcs([a, a])
    for key in ("arcs", "counted_arcs", "nq_pct", "arcs_per_km", "arc_energy_j_per_km"):
        assert two.summary[key] == pytest.approx(2.0 * a.summary[key], rel=1e-12)
    for key in ("mean_arc_ms", "max_arc_ms", "arc_peak_voltage_v"):
        assert two.summary[key] == pytest.approx(a.summary[key], rel=1e-12)
    with pytest.raises(ShapeError, match="results must be"):
        combine_arcs([])


def test_study_line_map_writes_one_map_per_case_summing_to_its_eta(tmp_path):
    study = tmp_path / "study.toml"
    study.write_text(
        '[base]\ncatenary = "en50318_2018"\nspeed_kmh = 300.0\nrepetitions = 3\n'
        'dynamics_overrides = { catenary = { spans = 6 }, simulation = { element_length_m = 1.0, dt_s = 1e-3, evaluation_first_span = 2, evaluation_spans = 2 } }\n'
        '[vary]\ncurrent = [200.0, 600.0]\n'
    )
    out = tmp_path / "out"
    res = CliRunner().invoke(main, ["study", str(study), "--out", str(out), "--workers", "1", "--line-map"])
    assert res.exit_code == 0, res.output
    table = pl.read_parquet(out / "results.parquet")
    maps = sorted((out / "line_maps").iterdir())
    assert len(maps) == 2
    sums = sorted(pl.read_parquet(p)["eta_share"].sum() for p in maps)
    assert sums == pytest.approx(sorted(table["eta"].to_list()), rel=1e-12)


def test_line_map_command_on_a_record_with_a_wear_law(short_run, tmp_path):
    path = tmp_path / "record.parquet"
    run_record(short_run, 600.0, window_only=False).with_columns(speed_kmh=pl.lit(300.0)).write_parquet(path)
    out = tmp_path / "map"
    args = ["line-map", "examples/en50318_2018.toml", "--record", str(path), "--repetitions", "5", "--out", str(out),
            "--wire-wear", "1e-9,1e-9,1e-9", "--section-mm2", "150", "--limit-mm2", "120", "--json"]
    res = CliRunner().invoke(main, args)
    assert res.exit_code == 0, res.output
    bins = pl.read_parquet(out / "line_map.parquet")
    assert {"wire_wear_mm2_per_100k_passes", "passes_until_limit"} <= set(bins.columns)
    worst = json.loads(res.stdout)["worst_wear"]
    rates = [w["wire_wear_mm2_per_100k_passes"] for w in worst]
    assert rates == sorted(rates, reverse=True) and rates[0] > 0.0
    res = CliRunner().invoke(main, [*args[:-7], "--wire-wear", "1,2"])
    assert res.exit_code == 2 and "--wire-wear = '1,2'" in res.output
