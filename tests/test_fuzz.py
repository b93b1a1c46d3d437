"""Property-based fuzzing of every public function.

One argument of a valid call (or one key of a valid TOML file) is replaced by a hostile value:
NaN, ±inf, ±1e300, 1e-300, 0, −1, 2**63, 2**64, strings, lists, dicts, bools, None, complex,
2-D, empty or non-contiguous arrays. Property: the call returns finite results, or raises a
pcspark error that is a ``ValueError``/``TypeError`` (``SimulationError`` for a diverged run) and
whose message names the argument (or TOML key) that was replaced. Examples per test are bounded
(``FUZZ``) so the whole file takes about a minute on CI; failures found are kept as regression
tests in tests/test_hardening.py.
"""

from __future__ import annotations

import functools
import math
import re

import numpy as np
import polars as pl
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import pcspark
from pcspark import dynamics, grid, wind
from pcspark.dynamics import tomllib
from pcspark.errors import PcsparkError, SimulationError

FUZZ = settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
SLOW_FUZZ = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])

_SCALARS = [
    math.nan, math.inf, -math.inf, 1e300, -1e300, 1e-300, -1e-300, 0, 0.0, -1, 5e-324,
    2**63, 2**64, -(2**64), 2**70, True, False, None, "abc", "", "1.5", 1j,
]
_CONTAINERS = [[], [1.0, 2.0], [[1.0, 2.0], [3.0, 4.0]], {}, {"a": 1}, (11.5, 1, 3, 20), object()]
_ARRAYS = [
    np.array([]),
    np.ones((2, 2)),
    np.arange(10.0)[::2],
    np.array([1.0, np.nan]),
    np.array([True, False]),
    np.array(["a", "b"]),
    np.array([1 + 1j]),
    np.array([1e308, 1e308]),
]

#: Any hostile value: a scalar, a container, an array, or a random float.
hostile = st.one_of(
    st.sampled_from(_SCALARS),
    st.sampled_from(_CONTAINERS),
    st.sampled_from(_ARRAYS),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(2**70), max_value=2**70),
)


def _finite(value) -> bool:
    if isinstance(value, (int, np.integer)):
        return True
    if isinstance(value, (float, np.floating)):
        return bool(np.isfinite(value))
    if isinstance(value, np.ndarray):
        return value.dtype.kind not in "fc" or bool(np.isfinite(value).all())
    if isinstance(value, pl.DataFrame):
        return all(_finite(value[c].to_numpy()) for c in value.columns if value[c].dtype.is_float())
    if isinstance(value, (tuple, list)):
        return all(_finite(v) for v in value)
    if isinstance(value, dict):
        return all(_finite(v) for v in value.values())
    if hasattr(value, "__dataclass_fields__"):
        return all(_finite(getattr(value, f)) for f in value.__dataclass_fields__ if not f.startswith("_"))
    return True


def check(call, name: str | None):
    """Run ``call``; it must give finite results or a named pcspark error."""
    try:
        result = call()
    except SimulationError:
        return None
    except PcsparkError as exc:
        assert isinstance(exc, (ValueError, TypeError)), repr(exc)
        if name is not None:
            assert name in str(exc), f"error does not name {name!r}: {exc}"
        return None
    assert _finite(result), f"non-finite result: {result!r}"
    return result


def fuzz_kwargs(fn, base: dict, data, *, names: dict | None = None):
    """Replace one argument of ``fn(**base)`` by a hostile value and check the outcome."""
    key = data.draw(st.sampled_from(sorted(base)))
    kwargs = dict(base, **{key: data.draw(hostile)})
    check(lambda: fn(**kwargs), (names or {}).get(key, key))


SPOT = dict(current_a=300.0, force_n=100.0, n_spots=11.5, hardness_pa=3.6e8, rho_strip_ohm_m=7e-6, rho_wire_ohm_m=2.39e-8)


@FUZZ
@given(st.data())
def test_spot_temperature(data):
    fuzz_kwargs(pcspark.spot_temperature, dict(SPOT, mu=0.85, lorenz=2.54e-8, theta0_k=293.15, model="kohlrausch"), data)


@FUZZ
@given(st.data())
def test_contact_resistance(data):
    base = {k: v for k, v in SPOT.items() if k != "current_a"}
    fuzz_kwargs(pcspark.contact_resistance, dict(base, mu=0.85), data)


@FUZZ
@given(st.data())
def test_voltage_margin(data):
    base = dict(speed_kmh=300.0, contact_width_m=0.025, amplitude_v=27.5e3, frequency_hz=50.0, breakdown_v=20.0, n_points=50)
    fuzz_kwargs(pcspark.voltage_margin, base, data)
    fuzz_kwargs(pcspark.voltage_margin, dict(base, detachment_s=3e-4), data)
    fuzz_kwargs(pcspark.detachment_time, dict(speed_kmh=300.0, contact_width_m=0.025), data)


_FORCE = 100.0 + 60.0 * np.sin(np.arange(200) * 0.1)
_CURRENT = np.full(200, 300.0)


@FUZZ
@given(st.data())
def test_spark_rate(data):
    base = dict(
        force_n=_FORCE, current_a=_CURRENT, material="paper", strip="pure-carbon", hardness_pa=3.6e8,
        rho_strip_ohm_m=7e-6, rho_wire_ohm_m=2.39e-8, boiling_k=2835.0, mu=0.85, lorenz=2.54e-8,
        theta0_k=293.15, repetitions=3, seed=1, spots=pcspark.SpotCounts(), first_repetition=0,
        n_threads=1, level=0.95, batch=2,
    )
    # The boiling point must lie above θ0: a bad θ0 may be reported against either.
    fuzz_kwargs(pcspark.spark_rate, base, data, names={"theta0_k": "_k", "boiling_k": "_k"})


@FUZZ
@given(st.data())
def test_spot_counts_and_trace(data):
    field = data.draw(st.sampled_from(["mean", "std", "minimum", "maximum"]))
    spots = pcspark.SpotCounts(**{field: data.draw(hostile)})
    name = {"minimum": "spot", "maximum": "spot"}.get(field, "spot")
    check(lambda: pcspark.spark_rate(_FORCE, _CURRENT, spots=spots), name)
    r = pcspark.spark_rate(_FORCE, _CURRENT, repetitions=2)
    check(lambda: r.trace(data.draw(hostile)), "repetition")


@FUZZ
@given(st.data())
def test_arc_model_and_arcs(data):
    base = {k: (0.0 if v is None else v) for k, v in pcspark.arc.ARC_DEFAULTS.items()}
    base.update(phase_rad=0.3, renewal_length_m=0.025, reignition_window_s=3e-4, voltage_model="habedank",
                cassie_tau_s=1e-5, mayr_tau_s=1e-4)
    fuzz_kwargs(pcspark.ArcModel, base, data)
    r = pcspark.spark_rate(_FORCE, _CURRENT, repetitions=2)
    gap = np.where(_FORCE > 100.0, -1e-3, 2e-3)
    arcs = dict(dt_s=5e-4, speed_kmh=300.0, gap_m=gap, position_m=np.arange(_FORCE.size) * 0.04, start_s=0.0,
                model=pcspark.ArcModel(step_s=1e-4), min_arc_s=0.005, n_threads=1)
    fuzz_kwargs(r.arcs, arcs, data)


@FUZZ
@given(hostile)
def test_materials(value):
    check(lambda: pcspark.wire_material(value), "material")
    check(lambda: pcspark.strip_resistivity(value), "strip")


_WIND = dict(speed_m_s=20.0, attack_angle_deg=20.0, height_m=6.0, roughness_m=0.05, coherence_decay=16.0)


@FUZZ
@given(st.data())
def test_wind(data):
    key = data.draw(st.sampled_from(sorted(_WIND)))
    c = wind.WindConditions(**dict(_WIND, **{key: data.draw(hostile)}))
    check(lambda: wind.spectra([0.1, 1.0], c), None)
    check(lambda: wind.buffeting_force(1.0, 0.5, c), None)
    ok = wind.WindConditions(20.0)
    fuzz_kwargs(lambda **k: wind.spectra(k["frequency_hz"], k["conditions"]), dict(frequency_hz=[0.1, 1.0], conditions=ok), data)
    fuzz_kwargs(wind.buffeting_force, dict(u_m_s=1.0, w_m_s=0.5, conditions=ok, diameter_m=0.0139, drag_coefficient=1.2, lift_coefficient=0.1), data)
    base = dict(conditions=ok, positions_m=[0.0, 10.0], duration_s=1.0, dt_s=0.05, frequencies=16, cutoff_hz=5.0, seed=0)
    fuzz_kwargs(wind.wind_field, base, data)


@FUZZ
@given(st.data())
def test_low_pass_and_check_ranges(data):
    base = dict(x=np.sin(np.arange(100) * 0.3), cutoff_hz=20.0, sample_hz=500.0)
    fuzz_kwargs(dynamics.low_pass, base, data)
    stats = {"mean_n": data.draw(hostile)}
    check(lambda: dynamics.check_ranges(stats, {"mean_n": (100.0, 120.0)}), "mean_n")


def test_current_at_rejects_non_finite_times():
    run = grid.GridRun(pl.DataFrame({"time_s": [0.0, 1.0], "current_a": [1.0, 2.0], "current_rms_a": [1.0, 2.0]}), pl.DataFrame(), 1.0, 1.0, 0.5, 0.0)
    for t in ([np.nan], [np.inf], [[0.5]], ["a"], [2.0]):
        check(lambda: run.current_at(t), "time_s")


#: A small valid catenary run: 4 spans, 2 m elements, 2 ms steps (≈ 0.3 s per run).
TINY = {
    "catenary": {"spans": 4},
    "simulation": {"element_length_m": 2.0, "dt_s": 2e-3, "evaluation_first_span": 1, "evaluation_spans": 1},
}


#: The same for a line of two tension sections with an overlap.
TINY_LINE = {"simulation": {"element_length_m": 2.0, "dt_s": 2e-3}}


def _leaves(table: dict, prefix: str = ""):
    """Every key path; an array of tables is a key, and so is each key of its tables (the
    table's index a path segment: ``line.section.0.start_m``)."""
    for k, v in table.items():
        path = f"{prefix}{k}"
        if isinstance(v, dict):
            yield from _leaves(v, path + ".")
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            yield path
            for i, x in enumerate(v):
                yield from _leaves(x, f"{path}.{i}.")
        else:
            yield path


def _mutated(text: str, data) -> tuple[dict, str]:
    """One key of ``text`` replaced by a hostile TOML value, deleted, or a typo key added."""
    doc = tomllib.loads(text)
    path = data.draw(st.sampled_from(sorted(_leaves(doc))))
    *parents, last = path.split(".")
    table = doc
    for p in parents:
        table = table[int(p)] if p.isdigit() else table[p]
    action = data.draw(st.sampled_from(["replace", "replace", "replace", "delete", "unknown"]))
    if action == "delete":
        del table[last]
    elif action == "unknown":
        table[last + "_typo"] = 1.0
        path = f"{path}_typo"
    else:
        table[last] = data.draw(
            st.sampled_from([math.nan, math.inf, -math.inf, 1e300, -1e300, 1e-300, 0, -1, 2**63 - 1, "abc", [], [1.0, 2.0], True])
        )
    return doc, path


@SLOW_FUZZ
@given(st.data())
def test_simulate_with_a_mutated_catenary(data):
    base = dynamics.tomllib.loads(dynamics.config_text("en50318_2018", TINY))
    doc, path = _mutated(dynamics.to_toml(base), data)
    # A key whose bad value makes a dependent key invalid is reported at either.
    check(lambda: pcspark.simulate(doc, 300.0), None)


_OPTIONAL_KEYS = {
    "simulation.start_m",
    "simulation.end_m",
    "irregularity.wavelength_m",
    "catenary.spans",
    "catenary.span_length_m",
    "catenary.span",
    "catenary.support",
    "line.section.spans",
    "line.section.span_length_m",
    "line.section.span",
    "line.section.support",
}


@SLOW_FUZZ
@given(st.data())
def test_simulate_many_with_a_hostile_entry(data):
    # One entry of two is mutated at one key (or the entry list itself is replaced): the runs
    # give finite results or an error that names the mutated entry (or the overrides).
    k = data.draw(st.integers(0, 1))
    entries = [_copy(TINY), _copy(TINY)]
    if data.draw(st.booleans()):
        entries[k], _ = _mutated(dynamics.to_toml(TINY), data)
        name = f"overrides[{k}]"
    else:
        entries = data.draw(hostile)
        name = "overrides"
    results = check(lambda: pcspark.simulate_many("en50318_2018", 300.0, entries), name)
    if isinstance(results, list) and isinstance(entries, list):
        assert len(results) == len(entries)


def _copy(table: dict) -> dict:
    return {k: _copy(v) if isinstance(v, dict) else v for k, v in table.items()}


@FUZZ
@pytest.mark.parametrize("name, small", [("en50318_2018", TINY), ("line_overlap", TINY_LINE)])
@given(st.data())
def test_catenary_errors_name_a_key_of_the_file(name, small, data):
    base = dynamics.tomllib.loads(dynamics.config_text(name, small))
    doc, path = _mutated(dynamics.to_toml(base), data)
    leaves = set(_leaves(doc)) | set(_leaves(base))
    keys = {re.sub(r"\.\d+(?=\.|$)", "", k) for k in leaves} | _OPTIONAL_KEYS
    try:
        pcspark._core.dynamics_check_config(dynamics.to_toml(doc))
    except PcsparkError as exc:
        m = re.match(r"invalid configuration at '([^']*)'|([\w.\[\]]+)(?: \(.*\))? = |length mismatch: ([\w.]+)", str(exc))
        named = re.sub(r"\[\d+\]", "", next(g for g in m.groups() if g is not None)) if m else None
        tables = {k.rsplit(".", 1)[0] for k in keys}
        assert named in keys or named in tables, f"{path}: {exc}"


@SLOW_FUZZ
@given(st.data())
def test_static_analysis(data):
    base = dict(config="en50318_2018", positions_m=[60.0, 70.0], force_n=100.0, overrides=TINY)
    fuzz_kwargs(dynamics.static_analysis, base, data, names={"config": None, "overrides": None})
    check(lambda: pcspark.simulate("en50318_2018", data.draw(hostile), overrides=TINY), "speed_kmh")


@FUZZ
@given(st.data())
def test_grid_validate_config(data):
    doc, path = _mutated(grid.example_config(), data)
    check(lambda: grid.validate_config(dynamics.to_toml(doc)), None)


_CELLS = st.sampled_from(["1.0", "-1", "0", "abc", "", "nan", "inf", "true", "1e400", "\"x\"", "1,2", "\u00e9"])


@FUZZ
@given(st.data())
def test_read_series(tmp_path_factory, data):
    rows = data.draw(st.lists(st.tuples(_CELLS, _CELLS, _CELLS), max_size=5))
    header = data.draw(st.sampled_from(["time_s,force_n,current_a", "t,force,current", "time_s,force_n", ""]))
    path = tmp_path_factory.mktemp("s") / data.draw(st.sampled_from(["s.csv", "s.parquet", "s.txt"]))
    path.write_text(header + "\n" + "\n".join(",".join(r) for r in rows) + "\n")
    frame = check(lambda: pcspark.read_series(path), None)
    if frame is not None:
        assert frame.columns == ["time_s", "force_n", "current_a"]
        assert np.all(np.diff(frame["time_s"].to_numpy()) > 0)


@pytest.mark.parametrize("value", [None, 1, 1.5, [], object()])
def test_read_series_path_types(value):
    check(lambda: pcspark.read_series(value), "path")


_STUDY = tomllib.loads((__import__("pathlib").Path(__file__).parents[1] / "examples" / "study_irregularity_material.toml").read_text())


@FUZZ
@given(st.data())
def test_study_file(data):
    """A study file with one key of [base] or [vary] replaced, deleted or misspelt: cases, or a
    pcspark error (the study schema names the key path itself)."""
    import copy

    from pcspark.study.schema import load_study

    doc = copy.deepcopy(_STUDY)
    table = data.draw(st.sampled_from(["base", "vary"]))
    key = data.draw(st.sampled_from(sorted(doc[table])))
    action = data.draw(st.sampled_from(["replace", "replace", "delete", "unknown"]))
    if action == "delete":
        del doc[table][key]
    elif action == "unknown":
        doc[table][key + "_typo"] = 1.0
    else:
        doc[table][key] = data.draw(hostile)
    cases = check(lambda: load_study(doc), None)
    if cases is not None:
        assert all(isinstance(c, dict) for c in cases[0])


def _cli(args) -> None:
    """A CLI call: success, or exit 2 with one ``pcspark: error:`` line and no traceback."""
    from click.testing import CliRunner

    from pcspark.cli import main

    r = CliRunner().invoke(main, [str(a) for a in args])
    assert r.exception is None or isinstance(r.exception, SystemExit), repr(r.exception)
    if r.exit_code != 0:
        assert r.exit_code == 2, r.output
        lines = [line for line in r.output.splitlines() if "error" in line.lower()]
        assert len(lines) == 1 and "Traceback" not in r.output, r.output


@FUZZ
@given(st.data())
def test_cli_spark_rate_with_corrupted_series(tmp_path_factory, data):
    rows = data.draw(st.lists(st.tuples(_CELLS, _CELLS, _CELLS), max_size=4))
    path = tmp_path_factory.mktemp("c") / data.draw(st.sampled_from(["s.csv", "s.parquet"]))
    body = "time_s,force_n,current_a\n" + "\n".join(",".join(r) for r in rows)
    path.write_bytes(data.draw(st.sampled_from([body.encode(), body.encode()[:7], b"\xff\xfe\x00", b"PAR1" + body.encode()])))
    extra = data.draw(st.sampled_from([[], ["--repetitions", 2**70], ["--threads", 0], ["--seed", -5], ["--material", ""]]))
    _cli(["spark-rate", "--input", path, *extra])


@SLOW_FUZZ
@given(st.data())
def test_cli_static_and_grid_with_corrupted_toml(tmp_path_factory, data):
    base = dynamics.tomllib.loads(dynamics.config_text("en50318_2018", TINY))
    doc, _ = _mutated(dynamics.to_toml(base), data)
    text = dynamics.to_toml(doc)
    cut = data.draw(st.integers(min_value=0, max_value=len(text)))
    path = tmp_path_factory.mktemp("t") / "c.toml"
    path.write_text(data.draw(st.sampled_from([text, text[:cut], "# only a comment\n", ""])))
    _cli([data.draw(st.sampled_from(["static", "grid"])), path])


def _closing(figure):
    """``figure(**kwargs)`` with the figure closed (the fuzz makes many)."""
    import matplotlib.pyplot as plt

    def call(**kwargs):
        plt.close(figure(**kwargs))

    return call


@SLOW_FUZZ
@given(st.data())
def test_plot_arguments(data):
    from pcspark import plot

    spark = pcspark.spark_rate(_FORCE, _CURRENT, repetitions=2)
    fuzz_kwargs(_closing(plot.spark_run_figure), dict(result=spark, time_s=np.arange(200) * 1e-3, repetition=1), data)
    table = pl.DataFrame({"a_mm": [0.5, 1.0], "material": ["cu", "cusn"], "eta": [0.1, 0.2],
                          "eta_ci_low": [0.09, 0.19], "eta_ci_high": [0.11, 0.21]})
    fuzz_kwargs(_closing(plot.eta_vs_parameter_figure), dict(table=table, parameter="a_mm", group="material", paper={0.5: 0.1}),
                data, names={"paper": "paper"})
    fuzz_kwargs(_closing(plot.location_map_figure), dict(location_eta=[0.01, 0.02], span_m=60.0, droppers_m=[5.0, 55.0], label="x"),
                data)
    series = pl.DataFrame({"time_s": [0.0, 1.0], "current_a": [1.0, 2.0], "current_rms_a": [1.0, 2.0], "speed_m_s": [0.0, 1.0]})
    states = pl.DataFrame({"name": ["T1"], "start_s": [0.0], "duration_s": [1.0]})
    run = grid.GridRun(series, states, 1.0, 1.0, 0.5, 0.0)
    fuzz_kwargs(_closing(plot.grid_current_figure), dict(run=run, max_points=100), data)
    fuzz_kwargs(_closing(plot.contact_force_figure), dict(result=_tiny_run(), speed_kmh=300.0), data)


@functools.cache
def _tiny_run():
    return pcspark.simulate("en50318_2018", 300.0, overrides=TINY)


_WIND_TABLE = dict(speed_m_s=25.0, attack_angle_deg=40.0, height_m=6.0, roughness_m=0.05, coherence_decay=16.0, seed=1,
                   point_spacing_m=5.0, field_dt_s=0.05, cutoff_hz=5.0)


@FUZZ
@given(st.data())
def test_simulate_in_wind_with_a_hostile_wind_value(data):
    """A run in wind (the one-pass stepping about the mean-wind equilibrium, or the converged
    one; exact or linear cables) with one [wind] key hostile: finite results or a named error."""
    key = data.draw(st.sampled_from(sorted(_WIND_TABLE)))
    value = data.draw(st.one_of(st.sampled_from(_SCALARS), st.floats(-100.0, 100.0)))
    if isinstance(value, complex) or value is None:
        value = "abc"
    simulation = dict(TINY["simulation"], stepping=data.draw(st.sampled_from(["one-pass", "converged"])),
                      vertical_plane=data.draw(st.booleans()))
    overrides = {**TINY, "simulation": simulation, "wind": dict(_WIND_TABLE, **{key: value})}
    check(lambda: pcspark.simulate("en50318_2002", 300.0, overrides=overrides), None)


@functools.lru_cache(maxsize=1)
def _line_run():
    """A short coarse run and its spark rate, for the line map's fuzz."""
    r = pcspark.simulate("en50318_2002", 300.0, overrides={"simulation": {"vertical_plane": True, "dt_s": 2e-3, "element_length_m": 1.0}})
    f = r.contact_total.filter(pl.col("pantograph") == 0)["force_n"].to_numpy()
    return r, pcspark.spark_rate(f, np.full(f.size, 300.0), repetitions=2)


@SLOW_FUZZ
@given(st.data())
def test_line_map_and_contact_points_with_a_hostile_argument(data):
    from pcspark.linemap import contact_points, line_map

    r, spark = _line_run()
    fuzz_kwargs(lambda **k: line_map(r, spark, **k).bins, {"bin_m": 5.0, "pantograph": 0}, data)
    fuzz_kwargs(lambda **k: contact_points(r, repetitions=2, **k).eta, {"current_a": 300.0, "speed_kmh": 300.0, "pantograph": 0}, data)


@FUZZ
@given(st.data())
def test_read_record(tmp_path_factory, data):
    rows = data.draw(st.lists(st.tuples(_CELLS, _CELLS, _CELLS, _CELLS), max_size=6))
    header = data.draw(st.sampled_from(["time_s,x_m,force_n,current_a", "time_s,x_m,force_n,contact_loss", "time_s,x_m,force_n,gap_m", "time_s,force_n,x,current_a", ""]))
    path = tmp_path_factory.mktemp("r") / data.draw(st.sampled_from(["r.csv", "r.parquet"]))
    path.write_text(header + "\n" + "\n".join(",".join(r) for r in rows) + "\n")
    frame = check(lambda: pcspark.read_record(path), None)
    if frame is not None:
        assert frame.columns[:3] == ["time_s", "x_m", "force_n"]
        steps = np.diff(frame["time_s"].to_numpy())
        assert np.all(steps > 0) and np.all(steps <= 1.5 * np.median(steps))


_RECORD = pl.DataFrame({"time_s": np.arange(200) * 5e-4, "x_m": np.arange(200) * 0.04, "force_n": _FORCE, "current_a": _CURRENT})


@SLOW_FUZZ
@given(st.data())
def test_record_map_and_assessment_with_a_hostile_argument(data):
    from pcspark.linemap import record_map

    fuzz_kwargs(lambda **k: record_map(_RECORD, repetitions=2, **k).bins, {"current_a": 300.0, "speed_kmh": 300.0, "bin_m": 1.0}, data)
    m = record_map(_RECORD, speed_kmh=300.0, repetitions=2)
    # A criterion without a value or a limit holds null (not NaN): only the NaN and inf are faults.
    known = lambda t: t.with_columns(pl.col(pl.Float64).fill_null(0.0))  # noqa: E731
    fuzz_kwargs(lambda **k: known(pcspark.assessment(m, **k)), {"speed_kmh": 300.0, "per_km": False}, data)
    limits = {"supply": "ac", "mean_force_n": (50.0, 150.0), "std_ratio": 0.3, "max_force_n": 300.0, "nq_pct": 0.2, "contact_loss_pct": 1.0, "uplift_mm": 100.0}
    fuzz_kwargs(lambda **k: known(pcspark.assessment(m, speed_kmh=300.0, limits=pcspark.AssessmentLimits(**k))), limits, data)


@FUZZ
@given(st.data())
def test_split_current_with_a_hostile_argument(data):
    from pcspark.spark import split_current

    base = dict(forces_n=np.full((2, 5), 100.0), current_a=300.0, hardness_pa=3.6e8, rho_strip_ohm_m=7e-6, rho_wire_ohm_m=2.4e-8, n_spots=11.5, mu=0.85)
    fuzz_kwargs(split_current, base, data)


@FUZZ
@given(st.data())
def test_study_dynamics_overrides_are_checked_before_the_study_runs(data):
    from pcspark.study.schema import study_cases

    table = data.draw(st.sampled_from(["simulation", "catenary", "pantograph", "contact", "irregularity"]))
    key = data.draw(st.sampled_from(["dt_s", "element_length_m", "evaluation_spans", "end_m", "spans", "uplift_n", "stiffness_n_m", "amplitude_m", "unknown"]))
    value = data.draw(st.sampled_from(_SCALARS[:11] + ["abc", [], {}]))
    study = {"base": {"catenary": "en50318_2018", "dynamics_overrides": {table: {key: value}}}}
    check(lambda: study_cases(study), "dynamics_overrides")


@FUZZ
@given(st.data())
def test_wear_energies_law_and_fit(data):
    from pcspark import wear

    r = pcspark.spark_rate(_FORCE, _CURRENT, repetitions=2)
    gap = np.where(_FORCE > 100.0, -1e-3, 2e-3)
    base = dict(dt_s=5e-4, speed_kmh=300.0, friction_coefficient=0.22, gap_m=gap, position_m=np.arange(_FORCE.size) * 0.04,
                start_s=0.0, model=pcspark.ArcModel(step_s=1e-4), bin_m=1.0, n_threads=1)
    fuzz_kwargs(lambda **kw: wear.energies(r, **kw), base, data)
    table = pl.DataFrame({"friction_j_per_km": [2e4, 3e4, 1e4, 4e4, 2.5e4], "joule_j_per_km": [1e3, 3e3, 2e3, 5e2, 4e3],
                          "arc_j_per_km": [0.0, 1e4, 5e3, 2e3, 8e3]})
    k = {"k_friction": 1e-9, "k_joule": 1e-8, "k_arc": 2e-8}
    fuzz_kwargs(lambda **kw: wear.wear_rates(table, **kw), dict(wire=k, strip=k, arc_wire_fraction=0.5), data)
    fuzz_kwargs(wear.passes_until, dict(wire_wear_mm2_per_100k_passes=[1.0, 0.5], section_mm2=120.0, limit_mm2=96.0), data)
    fuzz_kwargs(lambda **kw: wear.fit(table, **kw), dict(measured=[1.0, 2.0, 1.5, 1.2, 2.2], arc_share=0.5), data)
