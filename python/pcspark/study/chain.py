"""One case of the chain: dynamics → F(k), x(k); current I(k); spark kernel → η, arcs,
spark location map, NQ.

- **Force.** The spark kernel sees the *unfiltered* contact force of the leading (or chosen)
  pantograph at the dynamics step, inside the EN 50318 evaluation window (``info["window_m"]``);
  the 0–20 Hz EN 50318 statistics and the unfiltered σ are reported beside η.
- **Current.** A constant; ``grid:Tn`` (the state's mean current, the paper's Table 6 method);
  ``grid-series:Tn`` (the state's time-resolved current, RMS envelope or with
  ``current_kind = "instantaneous"`` the magnitude of the 50 Hz waveform) resampled onto the
  dynamics step by :meth:`pcspark.GridRun.current_at`; or a measured series file. When the force
  and current series differ in length, ``series_fit = "cycle"`` (default) repeats the shorter one
  up to the longer (a 60 s state's whole current meets the periodic force of the evaluated spans),
  ``"cut"`` truncates both to the shorter.
- **Arcs.** The arc model (:mod:`pcspark.arc`, parameters from the ``arc`` key) runs over the same
  force, head-to-wire gap and current with the same seed and repetitions: arcs per repetition and
  per km, arc energy per km, durations, peak voltage and NQ = Σ durations of the arcs of at least
  ``min_arc_s`` / total time (EN 50317 / EN 50367), with the EN 50367 AC limit as a verdict.
- **Wear.** The energies that wear wire and strip per km of travel (:mod:`pcspark.wear`: friction
  work, Joule heat in the contact, arc energy) on the same series, cells and arcs, and with the
  ``wire_wear`` / ``strip_wear`` coefficients the wear.
- **Location map.** η per bin of the position within the span, folded over the evaluated spans
  (the bins sum to η), and the arc energy started in each bin (J per repetition).
- **Cache.** Dynamics runs are stored under ``cache_dir`` by :func:`dynamics_key`, the hash of the
  dynamics-relevant inputs only, so spark-only variations reuse one run.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import polars as pl

from ..dynamics import LineGeometry, config_text, line_geometry, simulate_many
from ..errors import ConfigError
from ..arc import ArcModel, ArcResult, run_arcs
from ..linemap import ContactPoints, map_of_series, points_of_series
from ..spark import SpotCounts, spark_rate
from .. import wear
from .schema import CASE_KEYS, validate_case, with_defaults
from .store import case_key
from .tables import rescale_force

#: Arc columns of a result row, from :attr:`pcspark.ArcResult.summary`.
ARC_COLUMNS = ("arcs", "counted_arcs", "nq_pct", "arcs_per_km", "arc_energy_j_per_km", "mean_arc_ms", "max_arc_ms", "arc_peak_voltage_v")

#: EN 50367 limit of the percentage of arcing NQ on AC lines at the line speed, % (EN 50367:2012
#: Table 6 / TSI ENE 4.2.16, from memory: the standards are not available to us). DC: 0.1 %.
NQ_LIMIT_AC_PCT = 0.2

_DYNAMICS_KEYS = tuple(name for name, key in CASE_KEYS.items() if key.dynamics)


# ---------------------------------------------------------------------------------------------
# Dynamics: overrides, cache key, cached run
# ---------------------------------------------------------------------------------------------


def _file_digest(path: str) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _wind_overrides(wind, seed: int) -> dict:
    """``{"wind": {...}}`` for the catenary TOML or {} when calm."""
    if wind == "off":
        return {}
    from .. import wind as _wind

    condition = _wind.WindConditions(**wind) if isinstance(wind, dict) else wind
    return _wind.wind_overrides(condition, seed=seed)


def _irregularity_profile(path: str) -> list[list[float]]:
    table = pl.read_csv(path) if not path.endswith(".parquet") else pl.read_parquet(path)
    missing = {"x_m", "dz_m"} - set(table.columns)
    if missing:
        raise ConfigError(f"irregularity_profile = {path!r}: missing column(s) {', '.join(sorted(missing))}")
    return [[float(x), float(z)] for x, z in zip(table["x_m"], table["dz_m"])]


def dynamics_overrides(case: dict) -> dict:
    """The nested TOML overrides of the catenary for a (defaults-filled) case."""
    wavelength = case["irregularity_wavelength_m"] or _first_window_span_m(case["catenary"])
    irregularity = {"amplitude_m": float(case["irregularity_amplitude_m"]), "wavelength_m": float(wavelength)}
    if case["irregularity_profile"]:
        irregularity["profile_m"] = _irregularity_profile(case["irregularity_profile"])
    overrides: dict = {"irregularity": irregularity}
    if case["pantograph_offsets_m"] is not None:
        overrides["train"] = {"pantograph_offsets_m": [float(x) for x in case["pantograph_offsets_m"]]}
    overrides.update(_wind_overrides(case["wind"], int(case["wind_seed"])))
    for table, values in (case["dynamics_overrides"] or {}).items():
        overrides[table] = {**overrides.get(table, {}), **values} if isinstance(values, dict) else values
    return overrides


def dynamics_key(case: dict) -> str:
    """SHA-256 (16 hex digits) of the dynamics-relevant inputs of a case: the catenary's text,
    the speed and the resolved overrides (irregularity, pantographs, wind, numerics). Current,
    material and spark parameters do not enter it."""
    full = with_defaults(case)
    inputs = {
        "catenary": hashlib.sha256(config_text(full["catenary"]).encode()).hexdigest(),
        "speed_kmh": float(full["speed_kmh"]),
        "overrides": dynamics_overrides(full),
    }
    return hashlib.sha256(json.dumps(inputs, sort_keys=True).encode()).hexdigest()[:16]


@dataclass(frozen=True)
class ForceRecord:
    """What the chain keeps of a dynamics run: the contact records of every pantograph and the
    EN 50318 statistics (0–20 Hz) per pantograph."""

    contact: pl.DataFrame
    stats: list[dict]
    info: dict

    @property
    def wires(self) -> int:
        """Contact wires of the line (tension sections)."""
        return int(self.info["wires"])

    def window(self, pantograph: int) -> pl.DataFrame:
        """time_s, x_m, force_n, gap_m of one pantograph inside the evaluation window
        (unfiltered) and, on a line of several wires, each wire's ``force_n_wire{w}`` and
        ``gap_m_wire{w}``."""
        lo, hi = self.info["window_m"]
        c = self.contact.filter(pl.col("pantograph") == pantograph)
        wires = [f"{name}_wire{w}" for w in range(self.wires) if self.wires > 1 for name in ("force_n", "gap_m")]
        return c.filter((pl.col("x_m") >= lo) & (pl.col("x_m") < hi)).select("time_s", "x_m", "force_n", "gap_m", *wires)

    def wire_series(self, window: pl.DataFrame) -> tuple[np.ndarray, np.ndarray]:
        """Forces (N) and gaps (m) of every wire in a :meth:`window`, shape (wires, steps)."""
        return tuple(np.stack([window[f"{name}_wire{w}"].to_numpy() for w in range(self.wires)]) for name in ("force_n", "gap_m"))


#: Columns of the contact record a dynamics cache file holds (and per wire on a line of
#: several, ``force_n_wire{w}``, ``gap_m_wire{w}``).
_RECORD_COLUMNS = ("time_s", "pantograph", "x_m", "force_n", "gap_m")


def _record(r) -> ForceRecord:
    info = {k: (list(v) if isinstance(v, tuple) else v) for k, v in r.info.items()}
    contact = r.contact_total.select(_RECORD_COLUMNS)
    wires = int(r.contact["wire"].max()) + 1
    info["wires"] = wires
    if wires > 1:
        per = [(r.wire_forces(p), r.wire_gaps(p)) for p in range(len(r.stats))]
        contact = contact.with_columns(
            pl.Series(f"{name}_wire{w}", np.concatenate([series[k][w] for series in per]))
            for w in range(wires) for k, name in enumerate(("force_n", "gap_m"))
        )
    return ForceRecord(contact, r.stats, info)


def _run_dynamics(cases: list[dict]) -> list[ForceRecord]:
    """The dynamics runs of full cases, those of one catenary and speed together
    (:func:`pcspark.simulate_many`: runs that share K_eff share its factorisation)."""
    groups: dict[tuple, list[int]] = {}
    for i, case in enumerate(cases):
        groups.setdefault((case["catenary"], float(case["speed_kmh"])), []).append(i)
    records: list[ForceRecord | None] = [None] * len(cases)
    for (catenary, speed), members in groups.items():
        runs = simulate_many(catenary, speed, overrides=[dynamics_overrides(cases[i]) for i in members])
        for i, r in zip(members, runs):
            records[i] = _record(r)
    return records


def _cache_files(cache_dir: Path, key: str) -> tuple[Path, Path]:
    return cache_dir / f"{key}.parquet", cache_dir / f"{key}.json"


def _read_cached(cache_dir: Path, key: str) -> ForceRecord | None:
    parquet, meta = _cache_files(cache_dir, key)
    if parquet.exists() and meta.exists():
        contact = pl.read_parquet(parquet)
        m = json.loads(meta.read_text())
        if set(_RECORD_COLUMNS) <= set(contact.columns) and "wires" in m["info"]:  # an older record is rerun
            return ForceRecord(contact, m["stats"], m["info"])
    return None


def _write_cached(cache_dir: Path, key: str, record: ForceRecord) -> None:
    """Written atomically, so side-by-side workers never read a partial file."""
    parquet, meta = _cache_files(cache_dir, key)
    cache_dir.mkdir(parents=True, exist_ok=True)
    suffix = f".tmp{os.getpid()}"
    record.contact.write_parquet(parquet.with_suffix(suffix))
    os.replace(parquet.with_suffix(suffix), parquet)
    meta.with_suffix(suffix).write_text(json.dumps({"stats": record.stats, "info": record.info}))
    os.replace(meta.with_suffix(suffix), meta)


def cached_dynamics_many(cases: list[dict], cache_dir: Path | None) -> list[ForceRecord]:
    """The dynamics runs of cases, from ``cache_dir`` where it holds their dynamics keys; the
    missing ones run together (:func:`_run_dynamics`) and are written to it."""
    full = [with_defaults(case) for case in cases]
    if cache_dir is None:
        return _run_dynamics(full)
    keys = [dynamics_key(case) for case in full]
    records = [_read_cached(cache_dir, key) for key in keys]
    missing = [i for i, r in enumerate(records) if r is None]
    for i, record in zip(missing, _run_dynamics([full[i] for i in missing])):
        _write_cached(cache_dir, keys[i], record)
        records[i] = record
    return records


def cached_dynamics(case: dict, cache_dir: Path | None) -> ForceRecord:
    """The dynamics run of a case, from ``cache_dir`` when it holds the same dynamics key."""
    return cached_dynamics_many([case], cache_dir)[0]


# ---------------------------------------------------------------------------------------------
# Current
# ---------------------------------------------------------------------------------------------


@functools.lru_cache(maxsize=4)
def _grid_run(grid_config: str | None):
    from ..grid import run_grid

    return run_grid(grid_config)


def _state(run, state: str) -> dict:
    row = run.states.filter(pl.col("name") == state)
    if row.height == 0:
        raise ConfigError(f"current: unknown state {state!r}; known: {', '.join(run.states['name'])}")
    return row.row(0, named=True)


def fit_lengths(n_force: int, n_current: int, fit: str) -> np.ndarray:
    """Step indices (force index, current index) of the combined series: ``cycle`` repeats the
    shorter series up to the longer one, ``cut`` truncates both to the shorter."""
    n = max(n_force, n_current) if fit == "cycle" else min(n_force, n_current)
    k = np.arange(n)
    return np.stack([k % n_force, k % n_current])


def current_series(case: dict, dt_s: float, n_force: int) -> tuple[np.ndarray | None, np.ndarray]:
    """I(k) on the dynamics step for a defaults-filled case, and the force indices to pair it
    with (None: the force series as it is, for a constant current)."""
    values = current_values(case, dt_s)
    if np.ndim(values) == 0:
        return None, np.full(n_force, values)
    idx = fit_lengths(n_force, values.size, case["series_fit"])
    return idx[0], values[idx[1]]


def current_values(case: dict, dt_s: float) -> float | np.ndarray:
    """The current of a defaults-filled case: a constant (A) for a number and ``grid:Tn``, the
    series on the dynamics step for ``grid-series:Tn`` and a file (A)."""
    current = case["current"]
    if not isinstance(current, str):
        return float(current)
    kind, _, state = current.partition(":")
    if kind == "grid":
        return float(_state(_grid_run(case["grid_config"]), state)["mean_current_a"])
    if kind == "grid-series":
        run = _grid_run(case["grid_config"])
        row = _state(run, state)
        start = row["start_s"]
        end = min(start + row["duration_s"], float(run.series["time_s"][-1]))
        t = start + dt_s * np.arange(int(np.floor((end - start) / dt_s)) + 1)
        return run.current_at(np.minimum(t, end), "rms" if case["current_kind"] == "rms" else "abs")
    return _file_current(current, dt_s)


def _file_current(path: str, dt_s: float) -> np.ndarray:
    """A measured current series (columns time_s, current_a) resampled linearly onto the dynamics
    step, starting at its first sample."""
    table = pl.read_parquet(path) if path.endswith(".parquet") else pl.read_csv(path)
    missing = {"time_s", "current_a"} - set(table.columns)
    if missing:
        raise ConfigError(f"current = {path!r}: missing column(s) {', '.join(sorted(missing))}")
    t_src = table["time_s"].cast(pl.Float64).to_numpy()
    if t_src.size < 2 or np.any(np.diff(t_src) <= 0):
        raise ConfigError(f"current = {path!r}: time_s must increase, with at least two samples")
    t = t_src[0] + dt_s * np.arange(int(np.floor((t_src[-1] - t_src[0]) / dt_s)) + 1)
    return np.abs(np.interp(t, t_src, table["current_a"].cast(pl.Float64).to_numpy()))


# ---------------------------------------------------------------------------------------------
# Arcs, location map
# ---------------------------------------------------------------------------------------------


def span_bins(x_m: np.ndarray, line: LineGeometry, bins: int) -> np.ndarray:
    """Bin index of each position within its own span (folded over the spans: bin k of every
    span covers the same fraction of its length)."""
    return np.minimum((line.span_fraction(x_m) * bins).astype(np.int64), bins - 1)


def location_map(x_m: np.ndarray, sparks: np.ndarray, repetitions: int, line: LineGeometry, bins: int) -> np.ndarray:
    """η per bin of the position in the span (folded over the evaluated spans): the sparks of
    all repetitions at the steps whose x falls in the bin, over (steps × repetitions), so that
    the bins sum to η."""
    b = span_bins(x_m, line, bins)
    counts = np.bincount(b, weights=np.asarray(sparks, dtype=float), minlength=bins)
    return counts / (len(x_m) * repetitions)


def energy_map(arcs: ArcResult, line: LineGeometry, bins: int) -> np.ndarray:
    """Arc energy per bin of the position in the span (folded over the spans), J per
    repetition: each arc's energy in the bin of its ignition position."""
    b = span_bins(arcs.events["x_m"].to_numpy(), line, bins)
    return np.bincount(b, weights=arcs.events["energy_j"].to_numpy(), minlength=bins) / arcs.repetitions


def case_line(case: dict) -> LineGeometry:
    """The line geometry of a case's catenary with its overrides."""
    full = with_defaults(case)
    return line_geometry(full["catenary"], full["dynamics_overrides"] or None)


def _first_window_span_m(catenary: str) -> float:
    """Length of the first evaluated span of a catenary, m."""
    line = line_geometry(catenary)
    s = int(line.span_of(line.window_m[0]))
    x = line.supports["x_m"]
    return float(x[s + 1] - x[s])


def span_layout(case: dict) -> tuple[float, list[float]]:
    """Length and dropper positions (m from its first support) of the first evaluated span of a
    case's catenary."""
    line = case_line(case)
    s = int(line.span_of(line.window_m[0]))
    x = line.supports["x_m"]
    droppers = line.droppers.filter(pl.col("span") == s)["x_m"]
    return float(x[s + 1] - x[s]), [float(p - x[s]) for p in droppers]


# ---------------------------------------------------------------------------------------------
# One case
# ---------------------------------------------------------------------------------------------


def _spark_kwargs(case: dict) -> dict:
    names = ("material", "strip", "hardness_pa", "rho_strip_ohm_m", "rho_wire_ohm_m", "boiling_k", "mu", "lorenz", "theta0_k")
    kwargs = {n: case[n] for n in names}
    if case["hardness_basis"] is not None:  # the Table 7 basis (pcspark.materials.HARDNESS_BASES)
        kwargs["hardness_basis"] = case["hardness_basis"]
    kwargs["spots"] = SpotCounts(mean=float(case["spots_mean"]))
    return kwargs


def _arc_current(case: dict, dt_s: float, n_force: int, current: np.ndarray) -> np.ndarray:
    """The arc model's current: the RMS envelope, from which it builds the 50 Hz waveform itself
    (the grid series' envelope where the kernel takes the waveform's magnitude)."""
    if case["current_kind"] == "instantaneous" and str(case["current"]).startswith("grid-series:"):
        return current_series({**case, "current_kind": "rms"}, dt_s, n_force)[1]
    return current


def _arc_model(case: dict) -> ArcModel:
    try:
        return ArcModel(**(case["arc"] or {}))
    except (ValueError, TypeError) as exc:
        raise ConfigError(f"arc: {exc}") from None


def _write_case_table(table: pl.DataFrame, case: dict, directory: Path) -> None:
    """A table of the case as ``directory/<case key>.parquet``, written atomically."""
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / f"{case_key(case)}.parquet"
    table.write_parquet(path.with_suffix(f".tmp{os.getpid()}"))
    os.replace(path.with_suffix(f".tmp{os.getpid()}"), path)


def _write_events(arcs: ArcResult, case: dict, arcs_dir: Path) -> None:
    """The case's arc events as ``arcs_dir/<case key>.parquet``."""
    _write_case_table(arcs.events, case, arcs_dir)


def _write_line_map(m, case: dict, line_maps_dir: Path) -> None:
    """The case's line-map bins as ``line_maps_dir/<case key>.parquet``."""
    _write_case_table(m.bins, case, line_maps_dir)


def window_frame(window: pl.DataFrame, idx: np.ndarray | None) -> pl.DataFrame:
    """The series of a line map of the steps the kernel saw (``idx``: the window's steps cycled
    to the current's length): ``time_s``, ``x_m``, ``force_n``, ``in_window``."""
    w = window.select("time_s", "x_m", "force_n") if idx is None else window.select("time_s", "x_m", "force_n")[idx]
    return w.with_columns(in_window=pl.lit(True))


def _wear(case: dict, points: ContactPoints, start_s: float) -> dict:
    """The energies that wear wire and strip per km of travel (:func:`pcspark.wear.energies`,
    summed over the contact points) and, with the case's coefficients, the wear
    (:func:`pcspark.wear.wear_rates`)."""
    gaps = points.gaps_m if points.gaps_m is not None else [None] * len(points.sparks)
    rows = [
        wear.energies(
            spark, arcs, dt_s=points.dt_s, speed_kmh=points.speed_kmh, friction_coefficient=float(case["friction_coefficient"]),
            gap_m=gap, position_m=points.x_m, start_s=start_s, bin_m=None,
        ).select(wear.ENERGY_COLUMNS)
        for spark, arcs, gap in zip(points.sparks, points.arcs, gaps)
    ]
    table = rows[0] if len(rows) == 1 else pl.concat(rows).sum()
    table = wear.wear_rates(table, wire=case["wire_wear"], strip=case["strip_wear"], arc_wire_fraction=float(case["arc_wire_fraction"]))
    return {c: float(table[c][0]) for c in table.columns}


def run_case(
    case: dict, cache_dir: str | Path | None = None, arcs_dir: str | Path | None = None, line_maps_dir: str | Path | None = None
) -> dict:
    """Run one case of the chain: dynamics → F(k), x(k); current I(k); spark kernel; arc model.

    Parameters
    ----------
    case : dict
        The case, keys of ``pcspark.study.schema.CASE_KEYS`` (every key optional).
    cache_dir : str or pathlib.Path, optional
        Dynamics cache directory; runs are stored there by :func:`dynamics_key` and reused
        (default: no cache).
    arcs_dir : str or pathlib.Path, optional
        Directory for the case's arc events, one parquet file per case key (default: none).
    line_maps_dir : str or pathlib.Path, optional
        Directory for the case's line map over its evaluation window
        (:func:`pcspark.linemap.map_of_series`, bins of ``line_map_bin_m``; they sum to its
        η), one parquet file per case key (default: none).

    Returns
    -------
    dict
        The flat result row: the EN 50318 statistics of the force (N, %), ``mean_current_a``,
        ``eta`` with ``eta_ci_low``/``eta_ci_high`` and ``expected_eta``, the arc columns
        :data:`ARC_COLUMNS` (``arcs`` and ``counted_arcs`` per repetition, ``nq_pct`` (%) with
        its limit and verdict, ``arcs_per_km``, ``arc_energy_j_per_km`` (J/km),
        ``mean_arc_ms``/``max_arc_ms`` (ms), ``arc_peak_voltage_v`` (V)), ``friction_j_per_km``,
        ``joule_j_per_km``, ``arc_j_per_km`` (J/km) and with coefficients
        ``wire_wear_mm2_per_100k_passes``, ``strip_wear_mm_per_10k_km``, ``location_eta`` (η per
        bin of the position in the span), ``location_arc_energy_j`` (arc energy per bin, J per
        repetition), ``dynamics_key``, ``wall_s`` (s).
    """
    start = time.perf_counter()
    full = with_defaults(validate_case(case))
    record = cached_dynamics(full, Path(cache_dir) if cache_dir is not None else None)
    p = int(full["pantograph"])
    if p >= len(record.stats):
        raise ConfigError(f"pantograph = {p}: the run has {len(record.stats)} pantograph(s)")
    window = record.window(p)
    dt = float(record.info["dt_s"])
    force_w, x_w, gap_w = (window[c].to_numpy() for c in ("force_n", "x_m", "gap_m"))
    idx, current = current_series(full, dt, force_w.size)
    force, x, gap = (force_w, x_w, gap_w) if idx is None else (force_w[idx], x_w[idx], gap_w[idx])
    arc_current = _arc_current(full, dt, force_w.size, current)
    arc_options = {"model": _arc_model(full), "min_arc_s": float(full["min_arc_s"])}
    spark_options = {"repetitions": full["repetitions"], "seed": full["seed"], **_spark_kwargs(full)}
    if full["force_std_n"] is not None:
        # The rescaled force decides contact and loss alone: the gap belongs to the force as run.
        force, gap = rescale_force(force, float(full["force_std_n"])), None
    if record.wires > 1 and full["force_std_n"] is None:
        forces, gaps = (w if idx is None else w[:, idx] for w in record.wire_series(window))
        points = points_of_series(
            forces, gaps, x, current, dt_s=dt, speed_kmh=float(full["speed_kmh"]), start_s=float(window["time_s"][0]),
            arc_current_a=arc_current, arc_model=arc_options["model"], min_arc_s=arc_options["min_arc_s"], **spark_options,
        )
    else:
        r = spark_rate(force, current, **spark_options)
        arcs = run_arcs(
            r._model, force, arc_current, dt_s=dt, speed_kmh=float(full["speed_kmh"]), gap_m=gap, position_m=x,
            start_s=float(window["time_s"][0]), repetitions=r.repetitions, seed=r.seed, first_repetition=r.first_repetition, **arc_options,
        )
        points = ContactPoints([r], [arcs], current[None, :], np.ones((1, r.steps), dtype=bool), None if gap is None else gap[None, :], x, dt, float(full["speed_kmh"]))
    arcs = points.arcs_together()
    if arcs_dir is not None:
        _write_events(arcs, case, Path(arcs_dir))
    if line_maps_dir is not None:
        _write_line_map(map_of_series(window_frame(window, idx), points, dt_s=dt, bin_m=float(full["line_map_bin_m"])), case, Path(line_maps_dir))
    sparks = points.spark_counts()
    worn = _wear(full, points, float(window["time_s"][0]))
    line = case_line(full)
    bins = int(full["location_bins"])
    loc = location_map(x, sparks, points.repetitions, line, bins)
    stats = record.stats[p]
    eta_ci = points.eta_ci()
    a = arcs.summary
    nq = float(a["nq_pct"])
    return {
        "mean_n": stats["mean_n"],
        "std_n": stats["std_n"],
        "std_unfiltered_n": float(force_w.std()),
        "min_n": stats["min_n"],
        "max_n": stats["max_n"],
        "contact_loss_pct": stats["contact_loss_pct"],
        "mean_current_a": float(current.mean()),
        "hardness_mpa": points.sparks[0].parameters["hardness_pa"] / 1e6,
        "steps": points.steps,
        "kernel_contact_loss_pct": 100.0 * float(np.mean(force <= 0.0)),
        "contact_points": record.wires if record.wires > 1 and full["force_std_n"] is None else 1,
        "eta": points.eta,
        "eta_ci_low": eta_ci[0],
        "eta_ci_high": eta_ci[1],
        "expected_eta": points.expected_eta,
        **{k: float(a[k]) for k in ARC_COLUMNS},
        "nq_limit_pct": NQ_LIMIT_AC_PCT,
        "nq_verdict": "pass" if nq <= NQ_LIMIT_AC_PCT else "fail",
        **worn,
        "location_eta": [float(v) for v in loc],
        "location_arc_energy_j": [float(v) for v in energy_map(arcs, line, bins)],
        "dynamics_key": dynamics_key(full),
        "dynamics_wall_s": float(record.info.get("wall_s", 0.0)),
        "wall_s": time.perf_counter() - start,
    }


__all__ = [
    "ARC_COLUMNS",
    "NQ_LIMIT_AC_PCT",
    "ForceRecord",
    "cached_dynamics",
    "case_line",
    "cached_dynamics_many",
    "current_series",
    "current_values",
    "dynamics_key",
    "dynamics_overrides",
    "energy_map",
    "fit_lengths",
    "location_map",
    "run_case",
    "span_bins",
    "span_layout",
]
