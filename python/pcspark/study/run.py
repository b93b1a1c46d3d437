"""`run_study`: a study file (or mapping) run resumably through :class:`~pcspark.study.Study`,
with the dynamics cache and ``DIR/results.parquet``."""

from __future__ import annotations

import functools
import json
import math
import os
from pathlib import Path
from typing import Callable

import polars as pl

from .chain import cached_dynamics_many, dynamics_key, run_case
from .schema import CASE_KEYS, load_study, with_defaults
from .store import Study, case_key, run_together

#: The result columns of ``results.parquet`` (beside each case's parameters).
RESULT_COLUMNS = (
    "mean_n", "std_n", "std_unfiltered_n", "min_n", "contact_loss_pct", "eta", "eta_ci_low",
    "eta_ci_high", "expected_eta", "arcs", "counted_arcs", "nq_pct", "arcs_per_km", "arc_energy_j_per_km",
    "mean_arc_ms", "max_arc_ms", "arc_peak_voltage_v", "wall_s",
)


#: Most dynamics runs in one batch of a study (they step side by side, sharing one factorisation).
MAX_DYNAMICS_BATCH = 8


def fill_cache_many(cases: list[dict], cache_dir: str) -> list[dict]:
    """Run (or find) the dynamics of cases in the cache, the missing ones together; each result
    names its key."""
    cached_dynamics_many(cases, Path(cache_dir))
    return [{"dynamics_key": dynamics_key(case)} for case in cases]


def fill_cache(case: dict, cache_dir: str) -> dict:
    """Run (or find) the dynamics of a case in the cache; the result names its key."""
    return fill_cache_many([case], cache_dir)[0]


def _factor_group(case: dict) -> str:
    """What decides whether two dynamics runs share K_eff, as far as the case tells it: the
    catenary, the speed and the numerics (the loads aside); runs with the same group are put
    next to each other, so that a batch holds runs that can step together."""
    full = with_defaults(case)
    numerics = (full["dynamics_overrides"] or {}).get("simulation", {})
    return json.dumps([full["catenary"], float(full["speed_kmh"]), numerics], sort_keys=True, default=str)


def dynamics_study(cases: list[dict], out: Path) -> Study:
    """The distinct dynamics runs of ``cases`` (one case per dynamics key, dynamics keys only) as
    a study of their own (``out/dynamics.jsonl``): run first, side by side, so the spark cases
    all hit the cache and no two workers compute the same run."""
    names = [n for n, k in CASE_KEYS.items() if k.dynamics]
    unique = {}
    for case in cases:
        unique.setdefault(dynamics_key(case), {n: case[n] for n in names if n in case})
    runner = functools.partial(fill_cache, cache_dir=str(out / "dynamics_cache"))
    return Study(sorted(unique.values(), key=_factor_group), runner, out / "dynamics.jsonl")


def dynamics_batch_size(runs: int, workers: int | None) -> int:
    """Dynamics runs per batch: at most :data:`MAX_DYNAMICS_BATCH`, and at least two batches per
    worker, so that every worker stays busy and a killed study loses at most the batches in
    flight (the finished ones are in the store)."""
    workers = workers or os.cpu_count() or 1
    return max(1, min(MAX_DYNAMICS_BATCH, math.ceil(runs / (2 * workers))))


def make_study(source, out: str | Path, *, arcs: bool = False, line_maps: bool = False) -> Study:
    """The :class:`Study` of a study file in ``out`` (store ``study.jsonl``, dynamics cache
    ``dynamics_cache/``, a sampling plan ``plan.json``; with ``arcs`` each case's arc events in
    ``arcs/``, with ``line_maps`` each case's line map in ``line_maps/``)."""
    out = Path(out)
    cases, _ = load_study(source, plan_dir=out)
    arcs_dir = str(out / "arcs") if arcs else None
    line_maps_dir = str(out / "line_maps") if line_maps else None
    runner = functools.partial(run_case, cache_dir=str(out / "dynamics_cache"), arcs_dir=arcs_dir, line_maps_dir=line_maps_dir)
    return Study(cases, runner, out / "study.jsonl")


def arc_events(study: Study, out: Path) -> pl.DataFrame:
    """The arc events of every finished case of ``study`` (written by its runs in ``out/arcs``),
    with the case's number in the case list as column ``case``."""
    frames = []
    for number, case in enumerate(study.cases):
        path = out / "arcs" / f"{case_key(case)}.parquet"
        if path.exists():
            frames.append(pl.read_parquet(path).with_columns(pl.lit(number, dtype=pl.Int64).alias("case")))
    if not frames:
        return pl.DataFrame(schema={"case": pl.Int64})
    table = pl.concat(frames)
    return table.select("case", *[c for c in table.columns if c != "case"])


def run_study(
    source,
    *,
    out: str | Path,
    workers: int | None = None,
    client=None,
    progress: Callable[[int, int], None] | None = None,
    dynamics_progress: Callable[[int, int], None] | None = None,
    retry_failed: bool = False,
    arcs: bool = False,
    line_maps: bool = False,
) -> pl.DataFrame:
    """Run (or resume) a study given as a TOML path or a mapping; returns the polars table (one
    row per case: its parameters then the results) and writes ``out/results.parquet``.

    ``workers`` cases run side by side (None: every core);
    ``client`` is an optional ``dask.distributed.Client``; ``retry_failed`` reruns cases stored
    as failed. The distinct dynamics runs (:func:`dynamics_study`, ``dynamics_progress``) and the
    cases (``progress``) share one pool: the dynamics runs go first, in batches of runs that step
    together and share one factorisation (:func:`pcspark.simulate_many`; as many batches as
    keep every worker busy), and each case as soon as its dynamics run is in the cache. With ``arcs``
    the arc events of every case go to ``out/arcs.parquet`` (case, repetition, start_s, x_m,
    duration_ms, energy_j, peak_voltage_v, kind, reignitions). With ``line_maps`` each case's line
    map over its evaluation window goes to ``out/line_maps/<case key>.parquet`` as the case runs
    (the bins of :func:`pcspark.linemap.map_of_series`; their ``eta_share`` sums to the case's η;
    a case finished before without ``line_maps`` keeps no map).
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    study = make_study(source, out, arcs=arcs, line_maps=line_maps)
    dynamics = dynamics_study(study.pending(), out)
    slots = sum(client.nthreads().values()) if client is not None else workers
    batches = {
        "run_cases": functools.partial(fill_cache_many, cache_dir=str(out / "dynamics_cache")),
        "batch_size": dynamics_batch_size(len(dynamics.pending(retry_failed=retry_failed)), slots),
    }
    _, table = run_together(
        [
            (dynamics, {"progress": dynamics_progress, "retry_failed": retry_failed, "opens": dynamics_key, **batches}),
            (study, {"progress": progress, "retry_failed": retry_failed, "results": out / "results.parquet", "gate": dynamics_key}),
        ],
        workers=workers,
        client=client,
    )
    if arcs:
        arc_events(study, out).write_parquet(out / "arcs.parquet")
    return table


__all__ = [
    "MAX_DYNAMICS_BATCH", "RESULT_COLUMNS", "arc_events", "dynamics_batch_size", "dynamics_study", "fill_cache",
    "fill_cache_many", "make_study", "run_study",
]
