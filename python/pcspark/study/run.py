"""`run_study`: a study file (or mapping) run resumably through :class:`~pcspark.study.Study`,
with the dynamics cache and ``DIR/results.parquet`` (issue 8)."""

from __future__ import annotations

import functools
import inspect
from pathlib import Path
from typing import Callable

import polars as pl

from .chain import run_case
from .schema import load_study
from .store import Study

#: The result columns of ``results.parquet`` (beside each case's parameters).
RESULT_COLUMNS = (
    "mean_n", "std_n", "std_unfiltered_n", "min_n", "contact_loss_pct", "eta", "eta_ci_low",
    "eta_ci_high", "expected_eta", "arcs", "nq_pct", "wall_s",
)


def _run_options(study: Study, workers: int | None, results: Path) -> dict:
    """``workers``/``results`` for Study.run where the store supports them (issue 10); until
    then cases run one after the other in this process."""
    accepted = inspect.signature(study.run).parameters
    options = {}
    if "workers" in accepted:
        options["workers"] = workers
    if "results" in accepted:
        options["results"] = results
    return options


def make_study(source, out: str | Path) -> Study:
    """The :class:`Study` of a study file in ``out`` (store ``study.jsonl``, dynamics cache
    ``dynamics_cache/``)."""
    cases, _ = load_study(source)
    out = Path(out)
    runner = functools.partial(run_case, cache_dir=str(out / "dynamics_cache"))
    return Study(cases, runner, out / "study.jsonl")


def run_study(
    source,
    *,
    out: str | Path,
    workers: int | None = None,
    client=None,
    progress: Callable[[int, int], None] | None = None,
) -> pl.DataFrame:
    """Run (or resume) a study given as a TOML path or a mapping; returns the polars table (one
    row per case: its parameters then the results) and writes ``out/results.parquet``.

    ``workers`` cases run side by side (None: every core) where the store supports it;
    ``client`` is an optional ``dask.distributed.Client``.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    study = make_study(source, out)
    table = study.run(client=client, progress=progress, **_run_options(study, workers, out / "results.parquet"))
    table.write_parquet(out / "results.parquet")
    return table


__all__ = ["RESULT_COLUMNS", "make_study", "run_study"]
