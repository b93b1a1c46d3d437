"""One test per class of failure: the process dies, it hangs, wrong exception types, results
holding inf, messages pointing at the wrong thing, questionable input accepted. Each call here is
one that could abort, hang, leak a foreign exception or return inf (< 5 s in all)."""

from __future__ import annotations

import re

import numpy as np
import pytest
from click.testing import CliRunner

import pcspark
from pcspark import ConfigError, ParameterError, ShapeError, dynamics, study, wind
from pcspark.cli import main

CFG = dynamics.example_config("en50318_2018")


# --- The process dies: sizes are checked against stated limits before anything is allocated.


@pytest.mark.parametrize("n", [10**12, 2**63, 2**64, 2**70])
def test_voltage_margin_points_are_limited(n):
    with pytest.raises(ParameterError, match=r"n_points = \d+ - is out of range: allowed integers \[2, 10000000\]"):
        pcspark.voltage_margin(n_points=n)


@pytest.mark.parametrize("n", [10**12, 2**63, 2**64])
def test_repetitions_are_limited(n):
    with pytest.raises(ParameterError, match=r"repetitions = \d+ .*\[1, 10000000\]"):
        pcspark.spark_rate([100.0], [10.0], repetitions=n)


def test_cli_repetitions_beyond_64_bits_exit_2(tmp_path):
    p = tmp_path / "s.csv"
    p.write_text("time_s,force_n,current_a\n0,100,10\n0.001,100,10\n")
    r = CliRunner().invoke(main, ["spark-rate", "--input", str(p), "--repetitions", "99999999999999999999"])
    assert r.exit_code == 2
    assert "repetitions = 99999999999999999999" in r.output and "Traceback" not in r.output


def test_core_limits_are_exposed_and_match_messages():
    assert pcspark._core.LIMITS["threads"] == 256
    with pytest.raises(ParameterError, match=r"n_points = 1 .*\[2, 10000000\] \(size limit\)"):
        pcspark._core.voltage_margin(27.5e3, 314.0, 3e-4, 1)


# --- It hangs: step counts and thread counts are bounded.


@pytest.mark.parametrize("speed", [1e-300, 1e-3, 0.5])
def test_slow_speed_is_rejected_before_stepping(speed):
    with pytest.raises(ParameterError, match=r"speed_kmh = .* km/h is out of range: allowed \[\d+\.\d+, 4\d\d\.\d\) .*2e6 time steps"):
        pcspark.simulate("en50318_2018", speed)


@pytest.mark.parametrize("n", [257, 10**6, 2**64])
def test_thread_count_is_bounded(n):
    with pytest.raises(ParameterError, match=r"n_threads = \d+ .*\[1, 256\]"):
        pcspark.spark_rate([100.0], [10.0], n_threads=n)


def test_wind_field_size_is_bounded():
    with pytest.raises(ParameterError, match=r"duration_s = .* samples: allowed at most 5e\+07"):
        wind.wind_field(wind.WindConditions(20.0), [0.0, 1.0], duration_s=1e300)


def test_mesh_size_is_bounded():
    text = re.sub(r"spans = 20 ", "spans = 9223372036854775807 ", CFG)
    with pytest.raises(ParameterError, match=r"catenary.spans = .* at most 2e5 wire elements"):
        pcspark.static_analysis(text)


def test_grid_run_length_is_bounded():
    text = pcspark.grid.example_config().replace("steps_per_cycle = 100", "steps_per_cycle = 20000")
    text = text.replace("max_duration_s = 3600.0", "max_duration_s = 86400.0")
    with pytest.raises(ParameterError, match=r"simulation.max_duration_s = 86400 s .* at most 1e9 RK4 steps"):
        pcspark.grid.validate_config(text)


# --- Wrong exception types leak: only pcspark errors (ValueError/TypeError subclasses) escape.


@pytest.mark.parametrize("kw", [{"seed": 2**64}, {"seed": -1}, {"first_repetition": 2**64}, {"batch": 2**70}])
def test_integers_beyond_64_bits_are_parameter_errors(kw):
    with pytest.raises(ParameterError, match=next(iter(kw))):
        pcspark.spark_rate([100.0], [10.0], **kw)


def test_static_analysis_without_span_length_is_a_config_error():
    text = re.sub(r"span_length_m = .*\n", "", CFG)
    with pytest.raises(ConfigError, match=r"at 'catenary.span_length_m': missing field"):
        pcspark.static_analysis(text)


def test_cli_static_on_a_comment_only_file(tmp_path):
    p = tmp_path / "c.toml"
    p.write_text("# only a comment\n")
    r = CliRunner().invoke(main, ["static", str(p)])
    assert r.exit_code == 2 and "missing field `catenary`" in r.output


def test_spots_of_the_wrong_type_is_a_shape_error():
    with pytest.raises(ShapeError, match="spots must be a pcspark.SpotCounts"):
        pcspark.spark_rate([100.0], [10.0], spots=(11.5, 1, 3, 20))


def test_empty_config_path_is_a_config_error():
    with pytest.raises(ConfigError, match="configuration file '' cannot be read"):
        pcspark.simulate("", 300.0)


def test_infinite_span_is_a_parameter_error():
    with pytest.raises(ParameterError, match=r"catenary.span_length_m = inf m .*\[1, 1000\] m"):
        pcspark.static_analysis(re.sub(r"span_length_m = .*\n", "span_length_m = inf\n", CFG))


def test_text_in_a_numeric_csv_column(tmp_path):
    p = tmp_path / "s.csv"
    p.write_text("time_s,force_n,current_a\n0,100,10\n0.001,abc,10\n")
    with pytest.raises(ConfigError, match=r"column 'force_n' must be numeric, found String \(row 2: 'abc'\)"):
        pcspark.read_series(p)


def test_non_utf8_config_file_is_named(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_bytes(b"\xff\xfe")
    r = CliRunner().invoke(main, ["simulate", str(p), "--speed-kmh", "300"])
    assert r.exit_code == 2 and "bad.toml" in r.output and "utf-8" in r.output


# --- Results hold inf: non-finite results are errors naming the input.


@pytest.mark.parametrize(
    "kw, name",
    [
        ({"current_a": 1e300}, r"current_a\[0\] = 1e300 A"),
        ({"force_n": 1e-300, "current_a": 1e150}, r"(force_n|current_a)\[0\]"),
        ({"hardness_pa": 1e308, "model": "kohlrausch"}, r"hardness_pa\[0\] = 1e308 Pa"),
    ],
)
def test_spot_temperature_never_returns_inf(kw, name):
    args = dict(current_a=300.0, force_n=100.0, n_spots=11.5, hardness_pa=3.6e8, rho_strip_ohm_m=7e-6, rho_wire_ohm_m=2.39e-8)
    args.update(kw)
    with pytest.raises(ParameterError, match=name + r".* spot_temperature_k\[0\] is finite"):
        pcspark.spot_temperature(**args)


def test_tiny_lorenz_is_out_of_range():
    with pytest.raises(ParameterError, match=r"lorenz = 5e-324 V\^2/K\^2 is out of range: allowed \[1e-9, 1e-6\]"):
        pcspark.spot_temperature(300.0, 100.0, 11.5, 3.6e8, 7e-6, 2.39e-8, lorenz=5e-324)


def test_contact_resistance_with_huge_spot_count():
    with pytest.raises(ParameterError, match=r"n_spots\[0\] = 1e300 .*contact_resistance_ohm\[0\] is finite"):
        pcspark.contact_resistance(100.0, 1e300, 3.6e8, 7e-6, 2.39e-8)


# --- Messages point at the wrong thing: the key path or parameter the user wrote.


def test_type_error_names_the_key_not_the_value():
    with pytest.raises(ConfigError, match=r"at 'catenary.stagger_m': invalid type: string \"abc\""):
        pcspark.simulate(CFG.replace("stagger_m = 0.2", 'stagger_m = "abc"'), 300.0)


def test_missing_field_names_its_own_table():
    with pytest.raises(ConfigError, match=r"at 'pantograph.static_uplift_n': missing field"):
        pcspark.simulate(CFG.replace("static_uplift_n = 70.0", ""), 300.0)


def test_messages_name_user_parameters_not_internal_ones():
    with pytest.raises(ParameterError, match=r"rho_wire_ohm_m\[0\] = -1"):
        pcspark.contact_resistance(100.0, 10.0, 3.6e8, 7e-6, -1.0)
    with pytest.raises(ParameterError, match=r"frequency_hz = -50(\.0)? Hz .*\[0\.001, 1e6\] Hz"):
        pcspark.voltage_margin(frequency_hz=-50.0)
    with pytest.raises(ParameterError, match=r"theta0_k = 1\.18\d*e\+?21 K .*\[1, 10000\] K"):
        pcspark.spark_rate([100.0], [10.0], theta0_k=2**70)


# --- Questionable input is accepted no more.


@pytest.mark.parametrize("times, row", [("0,0.002,0.001", 3), ("0,0.001,0.001", 3), ("0.002,0.001,0", 2)])
def test_time_must_increase_strictly(tmp_path, times, row):
    p = tmp_path / "s.csv"
    p.write_text("time_s,force_n,current_a\n" + "".join(f"{t},100,10\n" for t in times.split(",")))
    with pytest.raises(ConfigError, match=rf"column 'time_s' must increase strictly: row {row}"):
        pcspark.read_series(p)


def test_boolean_force_column_is_rejected(tmp_path):
    p = tmp_path / "s.csv"
    p.write_text("time_s,force_n,current_a\n0,true,10\n0.001,false,10\n")
    with pytest.raises(ConfigError, match=r"column 'force_n' must be numeric, found Boolean"):
        pcspark.read_series(p)
    with pytest.raises(ShapeError, match="force_n must be real numbers, got dtype bool"):
        pcspark.spark_rate(np.array([True, False]), [10.0, 10.0])


@pytest.mark.parametrize("bad", [float("nan"), -1.0, float("inf")])
def test_breakdown_voltage_is_validated(bad):
    with pytest.raises(ParameterError, match=r"breakdown_v = .* V is out of range"):
        pcspark.voltage_margin(breakdown_v=bad)


def test_empty_strip_name_is_an_error():
    with pytest.raises(ParameterError, match="unknown strip material ''"):
        pcspark.spark_rate([100.0], [10.0], strip="")


def test_first_repetition_cannot_wrap_the_stream_counter():
    with pytest.raises(ParameterError, match=r"first_repetition = 18446744073709551615 .*\[0, 18446744073709551614\]"):
        pcspark.spark_rate([100.0], [10.0], first_repetition=2**64 - 1)
    r = pcspark.spark_rate([100.0], [10.0], first_repetition=2**64 - 3, repetitions=2)
    assert r.repetitions == 2


# --- Found by tests/test_fuzz.py.


def test_low_pass_names_sample_hz_when_it_sets_the_bound():
    with pytest.raises(ParameterError, match=r"cutoff_hz = 20 Hz .*0\.45 \* sample_hz"):
        dynamics.low_pass(np.ones(10), 20.0, 1.0)


def test_wind_spectra_and_buffeting_stay_finite():
    with pytest.raises(ParameterError, match="spectrum is not finite .*speed_m_s=1e\\+300"):
        wind.spectra([0.1, 1.0], wind.WindConditions(1e300))
    with pytest.raises(ParameterError, match="buffeting force is not finite .*diameter_m = 1e\\+308"):
        wind.buffeting_force(1.0, 0.5, wind.WindConditions(20.0), diameter_m=1e308)


def test_wind_nyquist_message_names_the_cutoff():
    with pytest.raises(ParameterError, match=r"dt_s = 0.05 s .*0\.5 / cutoff_hz\] = \(0, 5e-301\] \(Nyquist of cutoff_hz = 1e300 Hz\)"):
        wind.wind_field(wind.WindConditions(20.0), [0.0, 10.0], duration_s=1.0, cutoff_hz=1e300)


@pytest.mark.parametrize("value", [None, 1.0, "text", [1, 2]])
def test_to_toml_needs_a_mapping(value):
    with pytest.raises(ShapeError, match="to_toml needs a mapping"):
        dynamics.to_toml(value)


@pytest.mark.parametrize("kw, name", [({"speed_kmh": 5e-324}, "speed_kmh"), ({"frequency_hz": 5e-324}, "frequency_hz"),
                                      ({"detachment_s": 1e307}, "detachment_s"),
                                      ({"speed_kmh": 4.044809553440212e306}, "speed_kmh")])  # Δt subnormal
def test_voltage_margin_extremes_found_by_the_fuzzer(kw, name):
    with pytest.raises(ParameterError, match=name):
        pcspark.voltage_margin(**kw)


def test_study_size_is_checked_before_its_cases_are_built():
    """A [vary] product, a [[case]] list or a [sampling] plan beyond the study limit is refused
    with the limit in the message, without building the cases."""
    from pcspark.study.limits import MAX_CASES
    from pcspark.study.schema import study_cases

    vary = {"current": [100.0 + i for i in range(1000)], "seed": list(range(1001))}
    with pytest.raises(pcspark.ConfigError, match=rf"vary: .*1001000 cases: allowed at most {MAX_CASES}"):
        study_cases({"base": {}, "vary": vary})
    sampling = {"method": "saltelli", "n": 2**40, "parameters": {"current": {"distribution": "uniform", "low": 1.0, "high": 2.0}}}
    with pytest.raises(pcspark.ConfigError, match=r"sampling.n: .* cases: allowed at most"):
        study_cases({"base": {}, "sampling": sampling})


@pytest.mark.parametrize(
    "call, error",
    [
        (lambda: study.current_table([100.0, 120.0], [300.0]), ShapeError),
        (lambda: study.current_table([100.0, 120.0], {"T5": "300"}), ShapeError),
        (lambda: study.current_table("abc", {"T5": 300.0}), ShapeError),
        (lambda: study.rescale_force([100.0, 120.0], "90"), ShapeError),
        (lambda: study.rescale_force([], 90.0), ParameterError),
        (lambda: study.rescale_force([100.0, np.nan], 90.0), ParameterError),
        (lambda: study.kernel_consistency({0.001: [100.0, 120.0]}), ParameterError),
        (lambda: study.kernel_consistency([100.0, 120.0], table=["table3"]), ParameterError),
        (lambda: study.kernel_consistency([[100.0], [120.0]]), ShapeError),
    ],
)
def test_paper_table_helpers_name_their_arguments(call, error):
    """The study/tables.py helpers answer bad arguments with pcspark's ValueError/TypeError subclasses."""
    with pytest.raises(error):
        call()


def test_window_touching_the_default_end_names_the_window_key():
    """A window ending one span before the line's end leaves the default simulation.end_m (one span
    past the window) at the line's end: the error names the key the user set, not end_m."""
    spans = 12
    overrides = {"catenary": {"spans": spans}, "simulation": {"evaluation_first_span": 2, "evaluation_spans": spans - 3}}
    with pytest.raises(ConfigError, match=r"simulation\.evaluation_spans.*leave at least 2"):
        dynamics.simulate("en50318_2002", 300.0, overrides=overrides)


def test_a_wind_field_with_a_vanishing_cutoff_is_refused_by_name():
    from pcspark.wind import WindConditions, wind_field

    for cutoff in (5e-324, 1e-300, 0.0):
        with pytest.raises(pcspark.ParameterError, match="cutoff_hz"):
            wind_field(WindConditions(20.0), positions_m=[0.0, 10.0], duration_s=1.0, dt_s=0.05, frequencies=16, cutoff_hz=cutoff, seed=0)
