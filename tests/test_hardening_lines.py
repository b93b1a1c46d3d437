"""Hardening of the surfaces of lines, batches, the current split and line maps: a batch equals
its single runs with windows, surveys, defects and several sections; runs that never reach
their window, deeply nested overrides, wrong objects and bad currents are refused by name; a
study with a bad override is refused before it runs; a batch reads its file and survey once."""

import numpy as np
import polars as pl
import pytest

import pcspark
from pcspark import dynamics, survey
from pcspark.errors import ConfigError, ParameterError, PcsparkError, ShapeError
from pcspark.linemap import LineMap, contact_points, line_map
from pcspark.spark import split_current

COARSE = {"element_length_m": 1.0, "dt_s": 2e-3, "vertical_plane": True}
WINDOW = {"spans": 2, "run_in_spans": 2, "run_out_spans": 2}
THROUGH_OVERLAP = {"start_m": 275.0, "end_m": 715.0}


def _same(a, b) -> None:
    assert a.contact.equals(b.contact) and a.contact_total.equals(b.contact_total)
    assert a.stats == b.stats and a.supports.equals(b.supports)


def _survey(tmp_path, name="survey.csv", dip_m=0.012) -> str:
    x = np.arange(0.0, 1160.0, 2.0)
    pl.DataFrame({"x_m": x, "height_m": -dip_m * np.exp(-(((x - 580.0) / 6.0) ** 2))}).write_csv(tmp_path / name)
    return str(tmp_path / name)


def test_every_batch_entry_equals_its_single_run_with_windows_surveys_defects_and_sections(tmp_path):
    base = {"simulation": {**COARSE, **THROUGH_OVERLAP}}
    entries = [
        base,
        {"simulation": {**COARSE, **THROUGH_OVERLAP, "travelling_window": WINDOW}},
        {**base, "survey": {"file": _survey(tmp_path)}},
        {**base, "catenary": {"defects": [{"kind": "missing_dropper", "span": 8, "dropper": 4}]}},
        {**base, "irregularity": {"amplitude_m": 0.002, "wavelength_m": 55.0}},
    ]
    batch = pcspark.simulate_many("line_overlap", 300.0, entries)
    assert batch[1].info["windows"] > 1 and batch[0].info["windows"] == 1
    assert batch[2].contact_total["force_n"].to_numpy().tobytes() != batch[0].contact_total["force_n"].to_numpy().tobytes()
    for entry, run in zip(entries, batch):
        _same(run, pcspark.simulate("line_overlap", 300.0, overrides=entry))


def test_a_batch_reads_its_file_and_survey_once(tmp_path, monkeypatch):
    path = _survey(tmp_path)
    line = tmp_path / "line.toml"
    line.write_text(dynamics.example_config("line_overlap") + '\n[survey]\nfile = "survey.csv"\n')
    reads = []
    read = survey._read
    monkeypatch.setattr(survey, "_read", lambda p: reads.append(p) or read(p))
    entries = [{"simulation": {**COARSE, "dt_s": 1e-3 * (1.0 + k / 100.0)}} for k in range(50)] + [{"simulation": {"dt_s": float("nan")}}]
    with pytest.raises(PcsparkError, match=r"overrides\[50\].*simulation\.dt_s"):
        pcspark.simulate_many(line, 300.0, entries)
    assert len(reads) == 1 and str(reads[0]).endswith(path.split("/")[-1])


def test_a_survey_out_of_range_is_named_by_its_file_column_and_row(tmp_path):
    bad = _survey(tmp_path, "deep.csv", dip_m=0.25)
    with pytest.raises(ConfigError, match=r"survey\.file = '.*deep\.csv': height_m at row 288 = -0\.16\d* m is out of range: allowed \[-0\.1, 0\.1\] m"):
        pcspark.simulate("line_overlap", 300.0, overrides={"survey": {"file": bad}, "simulation": COARSE})
    x = np.arange(0.0, 1160.0, 2.0)
    pl.DataFrame({"x_m": x, "height_m": 0.0 * x, "stagger_m": np.where(x == 600.0, 1.5, 0.0)}).write_csv(tmp_path / "stagger.csv")
    with pytest.raises(ConfigError, match=r"stagger_m at row 300 = 1\.5 m is out of range: allowed \[-1, 1\] m"):
        dynamics.config_text("line_overlap", {"survey": {"file": str(tmp_path / "stagger.csv")}})


def test_a_run_that_never_reaches_its_window_is_refused_not_reported_as_inf():
    overrides = {"catenary": {"spans": 6}, "simulation": {**COARSE, "evaluation_first_span": 3, "evaluation_spans": 2, "end_m": 100.0}}
    with pytest.raises(ConfigError, match=r"simulation\.end_m.*evaluation window \[165, 275\] m .*without a sample"):
        pcspark.simulate("en50318_2018", 300.0, overrides=overrides)


def test_deeply_nested_overrides_are_refused_by_path():
    deep: dict = {}
    node = deep
    for _ in range(200):
        node["a"] = {}
        node = node["a"]
    for call in (lambda: pcspark.simulate("en50318_2018", 300.0, overrides={"simulation": deep}),
                 lambda: pcspark.simulate_many("en50318_2018", 300.0, [{"simulation": deep}])):
        with pytest.raises(ConfigError, match=r"simulation\.a\.a.*nested more than 16"):
            call()


@pytest.mark.parametrize(
    "kwargs, error, message",
    [
        ({"hardness_pa": 5e-324}, ParameterError, "hardness_pa"),
        ({"hardness_pa": -1.0}, ParameterError, "hardness_pa"),
        ({"current_a": np.inf}, ParameterError, "current_a"),
        ({"current_a": [1.0, np.nan, 3.0]}, ParameterError, r"current_a\[1\]"),
        ({"current_a": [1.0, 2.0]}, ShapeError, "current_a has 2 values"),
        ({"current_a": "x"}, ShapeError, "current_a"),
        ({"current_a": -5.0}, ParameterError, "current_a"),
        ({"forces_n": [[1.0, 2.0], [3.0]]}, ShapeError, "forces_n"),
        ({"forces_n": [["a", "b"]]}, ShapeError, "forces_n"),
        ({"forces_n": np.ones((2, 2, 2))}, ShapeError, "forces_n"),
        ({"forces_n": [[1.0, np.nan, 3.0]]}, ParameterError, r"forces_n\[0, 1\]"),
        ({"rho_wire_ohm_m": np.nan}, ParameterError, "rho_wire_ohm_m"),
        ({"n_spots": 0.0}, ParameterError, "n_spots"),
    ],
)
def test_split_current_refuses_bad_input_by_name(kwargs, error, message):
    base = dict(forces_n=np.full((2, 3), 100.0), current_a=300.0, hardness_pa=3.6e8, rho_strip_ohm_m=7e-6, rho_wire_ohm_m=2.4e-8)
    with pytest.raises(error, match=message):
        split_current(**{**base, **kwargs})


def test_split_current_shares_sum_to_the_current_where_any_point_touches():
    f = np.array([[100.0, 0.0, 0.0, 25.0], [100.0, 50.0, 0.0, 100.0]])
    s = split_current(f, [300.0, 300.0, 300.0, 300.0], 3.6e8, 7e-6, 2.4e-8)
    np.testing.assert_allclose(s.sum(axis=0), [300.0, 300.0, 0.0, 300.0])
    # Equal material: a point's share is sqrt(F_i) / sum sqrt(F) (R ∝ 1/sqrt(F), eq. 2, 7, 8).
    np.testing.assert_allclose(s[:, 3], 300.0 * np.sqrt([25.0, 100.0]) / (5.0 + 10.0))


@pytest.fixture(scope="module")
def run():
    return pcspark.simulate("en50318_2002", 300.0, overrides={"simulation": {**COARSE, "dt_s": 2e-3}})


@pytest.mark.parametrize("wrong", [None, "run.parquet", 3.0, pcspark.static_analysis])
def test_wrong_objects_are_shape_errors(run, wrong):
    with pytest.raises(ShapeError, match="dynamics must be a pcspark.DynamicsResult"):
        contact_points(wrong, 300.0, speed_kmh=300.0)
    with pytest.raises(ShapeError, match="dynamics must be a pcspark.DynamicsResult"):
        line_map(wrong, None)
    c = run.contact_total
    spark = pcspark.spark_rate(c["force_n"].to_numpy(), np.full(c.height, 300.0), repetitions=2)
    arcs = spark.arcs(dt_s=run.info["dt_s"], speed_kmh=300.0)
    with pytest.raises(ShapeError, match="spark must be"):
        line_map(run, arcs)
    with pytest.raises(ShapeError, match="arcs must be"):
        line_map(run, spark, spark)


def test_a_line_map_with_a_bad_table_is_refused_when_made(run):
    c = run.contact_total
    spark = pcspark.spark_rate(c["force_n"].to_numpy(), np.full(c.height, 300.0), repetitions=2)
    m = line_map(run, spark)
    with pytest.raises(ShapeError, match=r"features lacks column\(s\) kind, label, x_end_m, x_m"):
        LineMap(m.bins, pl.DataFrame({"a": [1]}), 2)
    with pytest.raises(ShapeError, match=r"bins lacks column\(s\) eta"):
        LineMap(m.bins.drop("eta"), m.features, 2)
    with pytest.raises(ShapeError, match="features must be a polars.DataFrame"):
        line_map(run, spark, features="supports")
    assert m.worst(3).height == 3


def test_a_study_with_a_bad_override_is_refused_before_it_runs(tmp_path):
    from pcspark.study.run import run_study

    for overrides, key in (
        ({"simulation": {"dt_s": float("nan")}}, r"simulation\.dt_s"),
        ({"simulation": {"unknown_key": 1.0}}, "unknown_key"),
        ({"simulation": {"travelling_window": {"spans": 0}}}, r"simulation\.travelling_window\.spans"),
    ):
        study = {"base": {"catenary": "en50318_2018", "repetitions": 2, "dynamics_overrides": overrides}, "vary": {"current": [100.0, 200.0]}}
        with pytest.raises(ConfigError, match=rf"base\.dynamics_overrides: .*{key}"):
            run_study(study, out=tmp_path / "s", workers=1, arcs=True)
        assert not (tmp_path / "s" / "study.jsonl").exists() or (tmp_path / "s" / "study.jsonl").read_text() == ""


def test_every_error_of_these_surfaces_is_a_documented_class(run):
    for call in (
        lambda: contact_points(run, [[1.0]], speed_kmh=300.0),
        lambda: contact_points(run, 300.0, speed_kmh=-1.0),
        lambda: pcspark.assessment(run, speed_kmh=float("nan")),
        lambda: pcspark.simulate_many("en50318_2002", 300.0, [{"simulation": {"travelling_window": {"spans": 0}}}]),
    ):
        with pytest.raises(PcsparkError) as info:
            call()
        assert isinstance(info.value, (ValueError, TypeError))


def test_a_defect_fifty_km_along_the_line_runs_as_near_the_origin():
    numerics = {"element_length_m": 1.0, "dt_s": 1e-3, "evaluation_first_span": 2, "evaluation_spans": 2}
    runs = []
    for start_m in (0.0, 50_000.0):
        catenary = {"spans": 6, "start_m": start_m, "defects": [{"kind": "missing_dropper", "span": 2, "dropper": 4}]}
        runs.append(pcspark.simulate("en50318_2018", 300.0, overrides={"catenary": catenary, "simulation": numerics}))
    near, far = runs
    assert far.info["window_m"] == (near.info["window_m"][0] + 50_000.0, near.info["window_m"][1] + 50_000.0)
    for key in ("mean_n", "std_n", "max_n", "min_n"):
        assert far.stats[0][key] == pytest.approx(near.stats[0][key], rel=1e-6, abs=1e-6)


def test_split_current_names_a_force_too_small_for_a_finite_resistance():
    with pytest.raises(ParameterError, match=r"forces_n .*force_n\[0\] = 5e-324 N"):
        split_current(np.full((2, 5), 5e-324), 300.0, 3.6e8, 7e-6, 2.4e-8)
