"""A [sampling] study through `pcspark study` and `pcspark sensitivity`: the plan goes into the
output directory and the indices rank the chain's parameters (one short dynamics run)."""

import json
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from pcspark.cli import main

sys.path.insert(0, str(Path(__file__).parent))
from test_chain import SHORT  # noqa: E402  (the chain tests' short line and coarse numerics)

pytest.importorskip("SALib")


def test_a_saltelli_study_of_the_chain_writes_its_plan_in_out_and_ranks_current_first(tmp_path):
    lines = ["[base]", "repetitions = 4", "seed = 3", "[base.dynamics_overrides.catenary]", "spans = 5",
             "[base.dynamics_overrides.simulation]"]
    lines += [f"{k} = {json.dumps(v)}" for k, v in SHORT["simulation"].items()]
    lines += [
        "[sampling]", 'method = "saltelli"', "n = 8", "seed = 2",
        "[sampling.parameters]",
        'current = { distribution = "uniform", low = 150.0, high = 400.0 }',
        'hardness_pa = { distribution = "normal", mean = 360e6, std = 5e6 }',
        'mu = { distribution = "uniform", low = 0.84, high = 0.86 }',
    ]
    (tmp_path / "study.toml").write_text("\n".join(lines) + "\n")
    out = tmp_path / "out"
    ran = CliRunner().invoke(main, ["study", str(tmp_path / "study.toml"), "--out", str(out), "--workers", "1", "--json"])
    assert ran.exit_code == 0, ran.output
    assert (out / "plan.json").exists() and not (tmp_path / "plan.json").exists()
    result = CliRunner().invoke(main, ["sensitivity", str(out), "--json"])
    assert result.exit_code == 0, result.output
    indices = {p["name"]: p for p in json.loads(result.output)["parameters"]}
    assert json.loads(result.output)["method"] == "saltelli"
    # η rises steeply with the current (Table 6); H ± 1.4 % and μ ± 1.2 % barely move it.
    assert indices["current"]["st"] > 0.8 and max(indices["hardness_pa"]["st"], indices["mu"]["st"]) < 0.1


def test_the_a_spot_mean_is_a_spark_only_case_key_and_eta_falls_as_it_rises(tmp_path):
    from test_chain import BASE

    from pcspark.study import dynamics_key, run_case

    cases = [{**BASE, "spots_mean": m} for m in (9.0, 11.5, 14.0)]
    assert len({dynamics_key(c) for c in cases}) == 1  # one dynamics run serves them all
    etas = [run_case(c, cache_dir=tmp_path)["eta"] for c in cases]
    # More a-spots in parallel: lower constriction resistance (eq. 2), cooler spots, fewer sparks.
    assert etas[0] > etas[1] > etas[2]
    assert run_case({**BASE}, cache_dir=tmp_path)["eta"] == etas[1]  # the default is the paper's 11.5
