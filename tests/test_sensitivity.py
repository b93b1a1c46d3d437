"""Sensitivity analysis through the study code path: Ishigami's known Sobol indices, a dummy
parameter at zero, Morris, regression coefficients of a linear model, and the CLI."""

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from pcspark.cli import main
from pcspark.errors import ConfigError
from pcspark.study import Study
from pcspark.study.sampling import plan, read_plan
from pcspark.study.sensitivity import analyse

sys.path.insert(0, str(Path(__file__).parent))
import study_cases  # noqa: E402

pytest.importorskip("SALib")

PI = math.pi
UNIFORM_PI = {"distribution": "uniform", "low": -PI, "high": PI}
ISHIGAMI = {f"x{i}": UNIFORM_PI for i in (1, 2, 3, 4)}  # x4: a dummy


def ishigami_exact():
    """Closed-form Sobol indices of Ishigami's function, a = 7, b = 0.1 (Ishigami & Homma 1990)."""
    a, b = 7.0, 0.1
    v1 = 0.5 * (1 + b * PI**4 / 5) ** 2
    v2 = a**2 / 8
    v13 = b**2 * PI**8 * (1 / 18 - 1 / 50)
    v = v1 + v2 + v13
    return {"x1": (v1 / v, (v1 + v13) / v), "x2": (v2 / v, v2 / v), "x3": (0.0, v13 / v), "x4": (0.0, 0.0)}


def run_study(directory, sampling, case_function):
    cases = plan(sampling, {}, directory)
    Study(cases, case_function, directory / "store.jsonl").run(workers=1, results=directory / "results.parquet")


@pytest.fixture(scope="module")
def ishigami_dir(tmp_path_factory):
    directory = tmp_path_factory.mktemp("ishigami")
    run_study(directory, {"method": "saltelli", "n": 1024, "seed": 3, "parameters": ISHIGAMI}, study_cases.ishigami)
    return directory


def test_ishigami_sobol_indices_match_the_closed_form(ishigami_dir):
    result = analyse(ishigami_dir)
    assert result["method"] == "saltelli" and result["output"] == "eta" and result["cases"] == 1024 * 6
    exact = ishigami_exact()
    for p in result["parameters"]:
        s1, st = exact[p["name"]]
        # Within the bootstrap 95 % interval SALib reports (the estimator is unbiased).
        assert abs(p["s1"] - s1) <= p["s1_conf"] + 1e-12, p
        assert abs(p["st"] - st) <= p["st_conf"] + 1e-12, p
        assert p["s1_conf"] < 0.12 and p["st_conf"] < 0.12  # intervals narrow enough to mean something
    dummy = result["parameters"][3]
    assert abs(dummy["s1"]) < 1e-12 and abs(dummy["st"]) < 1e-12


def test_morris_ranks_ishigami_and_gives_the_dummy_zero(tmp_path):
    run_study(tmp_path, {"method": "morris", "n": 40, "seed": 2, "levels": 4, "parameters": ISHIGAMI}, study_cases.ishigami)
    result = {p["name"]: p for p in analyse(tmp_path)["parameters"]}
    assert result["x4"]["mu_star"] == 0.0 and result["x4"]["sigma"] == 0.0
    assert min(result[n]["mu_star"] for n in ("x1", "x2", "x3")) > 1.0


def test_regression_coefficients_of_a_linear_model(tmp_path):
    unit = {"distribution": "uniform", "low": 0.0, "high": 1.0}
    run_study(tmp_path, {"method": "lhs", "n": 400, "seed": 1, "parameters": {"a": unit, "b": unit, "c": unit}}, study_cases.linear)
    result = analyse(tmp_path)
    src = {p["name"]: p["src"] for p in result["parameters"]}
    # A noise-free linear model: the fit recovers β = (2, 0.5, 0) exactly (R² = 1), so
    # SRC_j = β_j s_j / s_y with the sample's standard deviations (≈ 2/√4.25 and 0.5/√4.25 for
    # independent inputs; this LHS sample's inputs correlate by ≈ 0.07).
    x = {n: np.array([c[n] for c in read_plan(tmp_path / "plan.json")["cases"]]) for n in "abc"}
    s_y = (2 * x["a"] + 0.5 * x["b"]).std()
    assert src["a"] == pytest.approx(2 * x["a"].std() / s_y, abs=1e-9)
    assert src["b"] == pytest.approx(0.5 * x["b"].std() / s_y, abs=1e-9)
    assert abs(src["c"]) < 1e-9 and result["r2"] == pytest.approx(1.0, abs=1e-12)
    assert all(p["s1"] is None for p in result["parameters"])


def test_a_study_without_a_plan_ranks_its_varied_parameters(tmp_path):
    cases = [{"a": a, "b": b, "c": 1.0, "label": "x"} for a in (0.0, 0.5, 1.0) for b in (0.0, 1.0)]
    Study(cases, study_cases.linear, tmp_path / "store.jsonl").run(workers=1, results=tmp_path / "results.parquet")
    result = analyse(tmp_path)
    assert [p["name"] for p in result["parameters"]] == ["a", "b"] and result["method"] == "cases"


def test_missing_design_outputs_are_an_error(tmp_path):
    cases = plan({"method": "saltelli", "n": 8, "parameters": ISHIGAMI}, {}, tmp_path)
    Study(cases[:-3], study_cases.ishigami, tmp_path / "store.jsonl").run(workers=1, results=tmp_path / "results.parquet")
    with pytest.raises(ConfigError, match="3 of the plan's 48 design points have no finite output"):
        analyse(tmp_path)


def test_cli_prints_json_and_draws_the_chart(ishigami_dir, tmp_path):
    chart = tmp_path / "si.png"
    out = CliRunner().invoke(main, ["sensitivity", str(ishigami_dir), "--json", "--plot", str(chart)])
    assert out.exit_code == 0, out.output
    data = json.loads(out.output)
    assert data["output"] == "eta" and [p["name"] for p in data["parameters"]] == ["x1", "x2", "x3", "x4"]
    assert set(data["parameters"][0]) >= {"name", "s1", "s1_conf", "st", "st_conf"}
    assert chart.stat().st_size > 5000
    text = CliRunner().invoke(main, ["sensitivity", str(ishigami_dir)])
    assert text.exit_code == 0 and "x2" in text.output and "ST" in text.output
    bad = CliRunner().invoke(main, ["sensitivity", str(ishigami_dir), "--output", "nope"])
    assert bad.exit_code == 2 and "--output 'nope': not a column" in bad.output


def test_a_plan_kept_elsewhere_is_named_with_plan(ishigami_dir, tmp_path):
    import shutil

    shutil.copy(ishigami_dir / "results.parquet", tmp_path / "results.parquet")
    out = CliRunner().invoke(main, ["sensitivity", str(tmp_path), "--plan", str(ishigami_dir / "plan.json"), "--json"])
    assert out.exit_code == 0, out.output
    assert json.loads(out.output) == analyse(ishigami_dir)


def test_without_a_plan_the_inputs_are_the_case_keys_of_every_store(tmp_path):
    """A chain study keeps its dynamics runs in a store of their own, with fewer keys."""
    cases = [{"a": a, "b": b} for a in (0.0, 0.5, 1.0) for b in (0.0, 1.0)]
    Study(cases, study_cases.linear, tmp_path / "study.jsonl").run(workers=1, results=tmp_path / "results.parquet")
    Study([{"a": a} for a in (0.0, 0.5, 1.0)], study_cases.linear_a, tmp_path / "a_first.jsonl").run(workers=1)
    assert [p["name"] for p in analyse(tmp_path)["parameters"]] == ["a", "b"]
