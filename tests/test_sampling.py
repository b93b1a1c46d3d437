"""Sampling plans: the libraries' designs mapped through each distribution, written before the
study runs and read back on resume; bad tables get errors naming the key path."""

import json

import numpy as np
import pytest

from pcspark.errors import ConfigError
from pcspark.study import sampling
from pcspark.study.sampling import plan, read_plan

pytest.importorskip("SALib")

PARAMETERS = {
    "current": {"distribution": "uniform", "low": 100.0, "high": 400.0},
    "hardness_pa": {"distribution": "normal", "mean": 360e6, "std": 20e6, "low": 330e6},
    "rho": {"distribution": "lognormal", "mu": -11.87, "sigma": 0.2},
    "speed_kmh": {"distribution": "choice", "values": [250, 300]},
}
BASE = {"catenary": "en50318_2002", "speed_kmh": 300, "seed": 1}


def table(method, n, **extra):
    return {"method": method, "n": n, "seed": 7, "parameters": PARAMETERS, **extra}


@pytest.mark.parametrize(
    "method, n, expected",
    [("random", 50, 50), ("lhs", 50, 50), ("sobol", 64, 64), ("saltelli", 64, 64 * 6), ("grid", 3, 3 * 3 * 3 * 2)],
)
def test_each_method_gives_cases_within_their_distributions(tmp_path, method, n, expected):
    cases = plan(table(method, n), BASE, tmp_path)
    record = read_plan(tmp_path / "plan.json")
    assert len(record["design"]) == expected and len(cases) <= expected
    assert all(c["catenary"] == "en50318_2002" and c["seed"] == 1 for c in cases)
    current = np.array([c["current"] for c in cases])
    assert current.min() >= 100.0 and current.max() <= 400.0
    assert min(c["hardness_pa"] for c in cases) >= 330e6  # the normal is truncated at its low bound
    assert {c["speed_kmh"] for c in cases} == {250, 300}
    assert all(np.isfinite(c["rho"]) and c["rho"] > 0 for c in cases)


def test_lhs_puts_one_point_in_each_stratum_of_every_parameter(tmp_path):
    plan(table("lhs", 40), BASE, tmp_path)
    unit = np.array(read_plan(tmp_path / "plan.json")["unit"])
    for column in unit.T:
        assert sorted((column * 40).astype(int)) == list(range(40))


def test_grid_levels_span_a_uniform_range_and_take_every_choice(tmp_path):
    parameters = {"current": PARAMETERS["current"], "speed_kmh": PARAMETERS["speed_kmh"]}
    cases = plan({"method": "grid", "n": 4, "parameters": parameters}, {}, tmp_path)
    assert sorted({c["current"] for c in cases}) == [100.0, 200.0, 300.0, 400.0]
    assert len(cases) == 8


def test_distributions_follow_their_parameters(tmp_path):
    cases = plan({"method": "random", "n": 4000, "seed": 3, "parameters": PARAMETERS}, {}, tmp_path)
    rho = np.array([c["rho"] for c in cases])
    # Median of a lognormal is exp(mu); the sample median's standard error is ≈ 1.25 σ_ln/√n.
    assert abs(np.log(np.median(rho)) + 11.87) < 4 * 1.25 * 0.2 / np.sqrt(4000)
    hardness = np.array([c["hardness_pa"] for c in cases])
    from scipy import stats

    expected_mean = stats.truncnorm.mean(-1.5, np.inf, loc=360e6, scale=20e6)
    assert abs(hardness.mean() - expected_mean) < 4 * 20e6 / np.sqrt(4000)
    assert abs(np.mean([c["speed_kmh"] == 250 for c in cases]) - 0.5) < 4 * 0.5 / np.sqrt(4000)


def test_saltelli_repeats_of_a_choice_run_once_and_stay_in_the_design(tmp_path):
    cases = plan(table("saltelli", 8), BASE, tmp_path)
    record = read_plan(tmp_path / "plan.json")
    keys = {json.dumps(c, sort_keys=True) for c in cases}
    assert len(keys) == len(cases) < len(record["design"]) == 8 * 6
    names = record["names"]
    assert all(json.dumps({**BASE, **dict(zip(names, row))}, sort_keys=True) in keys for row in record["design"])


def test_the_plan_is_written_once_and_read_back_on_resume(tmp_path, monkeypatch):
    first = plan(table("lhs", 16), BASE, tmp_path)
    assert json.loads((tmp_path / "plan.json").read_text())["cases"] == first

    def no_drawing(*args):
        raise AssertionError("a resumed study must not draw its plan again")

    monkeypatch.setattr(sampling, "unit_points", no_drawing)
    assert plan(table("lhs", 16), BASE, tmp_path) == first
    with pytest.raises(ConfigError, match=r"plan.json was written for another \[sampling\] table"):
        plan(table("lhs", 32), BASE, tmp_path)
    with pytest.raises(ConfigError, match=r"another \[base\] table"):
        plan(table("lhs", 16), {**BASE, "seed": 2}, tmp_path)


def test_same_seed_same_plan(tmp_path):
    assert plan(table("sobol", 16), BASE, tmp_path / "a") == plan(table("sobol", 16), BASE, tmp_path / "b")
    assert plan(table("sobol", 16), BASE, tmp_path / "a") != plan({**table("sobol", 16), "seed": 8}, BASE, tmp_path / "c")


@pytest.mark.parametrize(
    "change, message",
    [
        ({"method": "halton"}, r"sampling.method = 'halton': expected one of grid, random"),
        ({"n": 100, "method": "sobol"}, r"sampling.n = 100: a sobol plan needs a power of two"),
        ({"n": 0}, r"sampling.n = 0: expected a whole number ≥ 1"),
        ({"seed": -1}, r"sampling.seed = -1"),
        ({"sample": 3}, r"sampling.sample: unknown key"),
        ({"parameters": {}}, r"sampling.parameters = \{\}: expected a table of at least one parameter"),
        ({"parameters": {"i": {"distribution": "uniform", "low": 1.0}}}, r"sampling.parameters.i.high: missing"),
        ({"parameters": {"i": {"distribution": "uniform", "low": 2.0, "high": 1.0}}}, r"sampling.parameters.i: low = 2.0 must be below high"),
        ({"parameters": {"i": {"distribution": "normal", "mean": 1.0, "std": -1.0}}}, r"sampling.parameters.i.std = -1.0: expected a positive"),
        ({"parameters": {"i": {"distribution": "normal", "mean": 1.0, "std": "a"}}}, r"sampling.parameters.i.std = 'a': expected a finite number"),
        ({"parameters": {"i": {"distribution": "choice", "values": []}}}, r"sampling.parameters.i.values = \[\]: expected a non-empty list"),
        ({"parameters": {"i": {"distribution": "weibull"}}}, r"sampling.parameters.i.distribution = 'weibull'"),
        ({"parameters": {"i": {"distribution": "uniform", "low": 0.0, "high": 1.0, "mean": 3}}}, r"sampling.parameters.i.mean: unknown key"),
        ({"second_order": "yes", "method": "saltelli", "n": 8}, r"sampling.second_order = 'yes'"),
    ],
)
def test_bad_sampling_tables_name_the_key_path(tmp_path, change, message):
    with pytest.raises(ConfigError, match=message):
        plan({**table("lhs", 8), **change}, BASE, tmp_path)
    assert not (tmp_path / "plan.json").exists()
