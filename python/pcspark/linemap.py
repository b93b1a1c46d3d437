"""Sparks and arcs along the line: the spark rate, the arcs and their energy per bin of position
(unfolded, not folded over the span), the line's features (supports, droppers, defects, survey
faults) beside them, the worst places and a summary per kilometre."""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass

import numpy as np
import polars as pl

from ._arrays import finite_series, integer, positive, real
from .arc import ArcResult
from .dynamics import DynamicsResult, config_text, line_geometry
from .errors import ParameterError, ShapeError
from .spark import SparkRateResult

#: Most bins of a line map.
MAX_BINS = 10_000_000

#: The gap given to a contact wire out of the head's reach (no arc can burn or restrike there), m.
OUT_OF_REACH_GAP_M = 1.0

#: Survey deviations of the contact-wire height at least this large (m) are marked as faults
#: (an assumed inspection threshold, not a standard's: a parameter of :func:`line_features`).
SURVEY_FAULT_M = 0.01

_FEATURE_SCHEMA = {"x_m": pl.Float64, "x_end_m": pl.Float64, "kind": pl.Utf8, "label": pl.Utf8}


@dataclass(frozen=True)
class LineMap:
    """Sparks and arcs per bin of position along the line, with the line's features.

    Attributes
    ----------
    bins : polars.DataFrame
        Per bin: ``x_start_m``, ``x_end_m``, ``steps`` (time steps whose contact point is in the
        bin), ``eta`` (sparks over steps × repetitions in the bin: the local spark rate),
        ``eta_share`` (the bin's sparks over all steps × repetitions: the bins sum to η) and,
        with arcs, ``arcs``, ``arc_energy_j`` (per repetition, each arc in the bin where it
        ignited), ``nq_pct`` (its arcs' burning time over the time spent in the bin).
    features : polars.DataFrame
        ``x_m``, ``x_end_m``, ``kind`` (``support``, ``dropper``, ``overlap``, ``defect``,
        ``survey``), ``label``.
    repetitions : int
        Monte Carlo repetitions of the spark (and arc) run.
    """

    bins: pl.DataFrame
    features: pl.DataFrame
    repetitions: int

    def at(self, x_start_m: float, x_end_m: float) -> str:
        """The features within [x_start_m, x_end_m) (an overlap when the two meet), joined by
        ``; `` (droppers counted, not listed; empty when there is none)."""
        f = self.features.filter((pl.col("x_m") < x_end_m) & (pl.col("x_end_m") >= x_start_m))
        f = f.filter((pl.col("x_m") >= x_start_m) | (pl.col("kind") == "overlap"))
        droppers = f.filter(pl.col("kind") == "dropper").height
        labels = f.filter(pl.col("kind") != "dropper")["label"].to_list()
        return "; ".join(labels + ([f"{droppers} dropper{'s' if droppers > 1 else ''}"] if droppers else []))

    def worst(self, n: int = 10, by: str = "eta", *, window_only: bool = True) -> pl.DataFrame:
        """The ``n`` bins with the highest ``by`` (a column of :attr:`bins`), with what is there
        (with ``window_only``, among the bins in the evaluation window).

        Returns
        -------
        polars.DataFrame
            ``x_start_m``, ``x_end_m``, ``what`` (the features in the bin), ``eta`` and, with
            arcs, ``nq_pct`` and ``arc_energy_j``, highest first.
        """
        n = integer("n", n, lo=1)
        allowed = [c for c in self.bins.columns if c not in ("x_start_m", "x_end_m", "in_window", "steps")]
        if by not in allowed:
            raise ParameterError(f"by = {by!r} is not one of {', '.join(allowed)}")
        rows = self.bins.filter((pl.col("steps") > 0) & (pl.col("in_window") | (not window_only)))
        top = rows.sort(by, descending=True, maintain_order=True).head(n)
        what = [self.at(a, b) for a, b in zip(top["x_start_m"], top["x_end_m"])]
        keep = [c for c in ("eta", "nq_pct", "arc_energy_j") if c in top.columns] + ([by] if by not in ("eta", "nq_pct", "arc_energy_j") else [])
        return top.select("x_start_m", "x_end_m", *keep).insert_column(2, pl.Series("what", what, dtype=pl.Utf8))

    def per_km(self) -> pl.DataFrame:
        """Per kilometre of line (by the bins' start): ``km``, ``steps``, ``eta`` (sparks over
        steps × repetitions) and, with arcs, ``arcs`` and ``arc_energy_j`` (per repetition) and
        ``nq_pct``."""
        b = self.bins.with_columns(km=(pl.col("x_start_m") // 1000.0).cast(pl.Int64))
        sums = [pl.col("steps").sum(), (pl.col("eta") * pl.col("steps")).sum().alias("_sparks")]
        if "arcs" in b.columns:
            sums += [pl.col("arcs").sum(), pl.col("arc_energy_j").sum(), (pl.col("nq_pct") * pl.col("steps")).sum().alias("_nq")]
        out = b.group_by("km", maintain_order=True).agg(sums)
        out = out.with_columns(eta=pl.col("_sparks") / pl.col("steps").clip(lower_bound=1)).drop("_sparks")
        if "arcs" in b.columns:
            out = out.with_columns(nq_pct=pl.col("_nq") / pl.col("steps").clip(lower_bound=1)).drop("_nq")
        return out


def line_features(config, overrides=None, *, survey_fault_m: float = SURVEY_FAULT_M, result: DynamicsResult | None = None) -> pl.DataFrame:
    """The features of a catenary or line file along the line: supports, droppers, overlaps
    (from the start of each tension section after the first to the end of the one before),
    defects (a missing or slack dropper, a hard point) and survey faults (local extremes of the
    surveyed height deviation at least ``survey_fault_m`` in size).

    Parameters
    ----------
    config : str, path or mapping
        The catenary or line (as :func:`pcspark.simulate` takes it, a shipped name included).
    overrides : mapping, optional
        Nested overrides, as :func:`pcspark.simulate` takes them.
    survey_fault_m : float, default 0.01
        Smallest survey deviation marked as a fault, m.
    result : DynamicsResult, optional
        A run of it: its droppers table gives the shape-found dropper positions (else they are
        read from the design).

    Returns
    -------
    polars.DataFrame
        ``x_m``, ``x_end_m`` (the end of an overlap; ``x_m`` for a point), ``kind``, ``label``,
        sorted by position.
    """
    survey_fault_m = positive("survey_fault_m", survey_fault_m, "m")
    data = tomllib.loads(config_text(config, overrides))
    geometry = line_geometry(config, overrides)
    rows = [(x, x, "support", f"support at {x:.1f} m") for x in geometry.supports["x_m"].to_list()]
    droppers = result.droppers if result is not None else geometry.droppers
    rows += [(x, x, "dropper", "dropper") for x in droppers["x_m"].to_list()]
    sections = [data["catenary"], *data.get("line", {}).get("section", [])]
    supports = [_section_supports(c) for c in sections]
    for k in range(1, len(sections)):
        a, b = supports[k][0], supports[k - 1][-1]
        rows.append((a, b, "overlap", f"overlap of sections {k - 1} and {k} ({a:.0f}–{b:.0f} m)"))
    for k, c in enumerate(sections):
        rows += [(x, x, "defect", f"{label} (section {k})" if len(sections) > 1 else label) for x, label in _defects(c, supports[k])]
    rows += [(x, x, "survey", label) for x, label in _survey_faults(data.get("irregularity", {}).get("profile_m", []), survey_fault_m)]
    return pl.DataFrame(rows, schema=_FEATURE_SCHEMA, orient="row").sort("x_m", maintain_order=True)


def _section_supports(c: dict) -> list[float]:
    """Support positions of one tension section's table, m."""
    lengths = [float(t["length_m"]) for t in c["span"]] if "span" in c else [float(c["span_length_m"])] * int(c["spans"])
    return list(np.cumsum([float(c.get("start_m", 0.0)), *lengths]))


def _defects(c: dict, supports: list[float]) -> list[tuple[float, str]]:
    """Position and label of each of a section's defects."""
    out = []
    for d in c.get("defects", []):
        if d["kind"] == "hard_point":
            out.append((float(d["x_m"]), f"hard point {d.get('mass_kg', '')} kg".replace("  ", " ")))
            continue
        s, j = int(d["span"]), int(d["dropper"])
        own = c["span"][s].get("dropper_positions_m") if "span" in c else None
        x = supports[s] + float((own or c["droppers"]["positions_m"])[j])
        extra = f" by {d['slack_m']} m" if "slack_m" in d else ""
        out.append((x, f"{d['kind'].replace('_', ' ')}{extra} (span {s}, dropper {j})"))
    return out


def _survey_faults(profile, threshold_m: float) -> list[tuple[float, str]]:
    """Local extremes of |deviation| ≥ threshold in a height table [[x_m, dz_m], ...]."""
    if not profile:
        return []
    x, dz = np.asarray(profile, dtype=float).T
    a = np.abs(dz)
    peak = (a >= threshold_m) & (a >= np.r_[0.0, a[:-1]]) & (a > np.r_[a[1:], 0.0])
    return [(float(xi), f"survey {di * 1e3:+.0f} mm") for xi, di in zip(x[peak], dz[peak])]


@dataclass(frozen=True)
class ContactPoints:
    """The spark and arc models run per contact point (per contact wire on the head).

    Attributes
    ----------
    sparks : list of SparkRateResult
        Per wire: the spark kernel on that wire's force and its share of the current (its
        contact-loss steps count only where ``active``).
    arcs : list of ArcResult or None
        Per wire: the arc model on the same series and that wire's gap (None: not run).
    current_a : numpy.ndarray
        Per wire and step: its share of the pantograph current, A (during a contact loss all of
        it on the wire nearest the head).
    active : numpy.ndarray
        Per wire and step: the point exists, i.e. the wire touches the head, or no wire does and
        this one is the nearest (the contact loss is this point's).
    """

    sparks: list
    arcs: list | None
    current_a: np.ndarray
    active: np.ndarray

    def spark_counts(self) -> np.ndarray:
        """Sparks per step summed over the repetitions and the contact points."""
        return sum(s.spark_counts() * a for s, a in zip(self.sparks, self.active))

    @property
    def eta(self) -> float:
        """Spark events per step, summed over the contact points (a step where two points spark
        counts twice)."""
        return float(self.spark_counts().sum() / (self.sparks[0].steps * self.sparks[0].repetitions))


def contact_points(
    dynamics: DynamicsResult,
    current_a,
    *,
    pantograph: int = 0,
    arcs: bool = True,
    speed_kmh: float,
    **spark_kwargs,
) -> ContactPoints:
    """Run the spark (and arc) model per contact point of one pantograph: through an overlap the
    head touches two wires, each a contact of its own; the current divides between them by their
    contact resistances (:func:`pcspark.spark.split_current`, eq. 2, 7, 8).

    Parameters
    ----------
    dynamics : DynamicsResult
        The run (a line of one wire gives one point, the run's summed force).
    current_a : float or array_like
        Pantograph current, A (scalar or one per step of the run).
    pantograph : int, default 0
        Which pantograph.
    arcs : bool, default True
        Also run the arc model per point (with that wire's gap; +inf out of reach).
    speed_kmh : float
        Train speed, km/h (for the arc model).
    **spark_kwargs
        As :func:`pcspark.spark_rate` (material, repetitions, seed, ...).

    Returns
    -------
    ContactPoints
        While no point touches (a contact loss), the whole current is given to the wire nearest
        the head, where the arc burns.
    """
    from .spark import spark_rate, split_current

    pantograph = integer("pantograph", pantograph, 0, len(dynamics.stats) - 1)
    speed_kmh = positive("speed_kmh", speed_kmh, "km/h")
    forces = dynamics.wire_forces(pantograph)
    current_a = _current(current_a, forces.shape[1])
    probe = spark_rate(forces[:, :1].sum(axis=0), np.ones(1), **{**spark_kwargs, "repetitions": 1})
    p = probe.parameters
    shares = split_current(forces, current_a, p["hardness_pa"], p["rho_strip_ohm_m"], p["rho_wire_ohm_m"], n_spots=p["spots"].mean, mu=p["mu"])
    gaps = _wire_gaps(dynamics, pantograph, forces.shape)
    # While no point touches, the current is the arc's: on the wire nearest the head.
    lost = ~(forces > 0.0).any(axis=0)
    nearest = np.argmin(gaps, axis=0)
    shares[nearest[lost], np.flatnonzero(lost)] = current_a[lost]
    active = forces > 0.0
    active[nearest[lost], np.flatnonzero(lost)] = True
    total = dynamics.contact_total.filter(pl.col("pantograph") == pantograph)
    sparks, arc_runs = [], [] if arcs else None
    for w in range(forces.shape[0]):
        r = spark_rate(forces[w], shares[w], **spark_kwargs)
        sparks.append(r)
        if arcs:
            arc_runs.append(r.arcs(dt_s=float(dynamics.info["dt_s"]), speed_kmh=speed_kmh, gap_m=gaps[w], position_m=total["x_m"].to_numpy()))
    return ContactPoints(sparks, arc_runs, shares, active)


def _current(current_a, steps: int) -> np.ndarray:
    """The pantograph current per step: a finite, non-negative scalar or one value per step, A."""
    scalar = np.ndim(current_a) == 0
    arr = np.array([real("current_a", current_a, "A")]) if scalar else finite_series("current_a", current_a, "A")
    if arr.size == 1:
        arr = np.full(steps, arr[0])
    if arr.size != steps:
        raise ShapeError(f"current_a has {arr.size} values: give one or one per step of the run ({steps})")
    if (arr < 0.0).any():
        k = int(np.flatnonzero(arr < 0.0)[0])
        raise ParameterError(f"current_a[{k}] = {arr[k]} A is out of range: allowed [0, inf) A")
    return arr


def _wire_gaps(dynamics: DynamicsResult, pantograph: int, shape: tuple[int, int]) -> np.ndarray:
    """Head-to-wire gap of every wire at every step, m (a large gap where out of reach)."""
    c = dynamics.contact.filter(pl.col("pantograph") == pantograph)
    out = np.full(shape, OUT_OF_REACH_GAP_M)
    index = np.searchsorted(dynamics.steps["time_s"].to_numpy(), c["time_s"].to_numpy())
    out[c["wire"].to_numpy(), index] = c["gap_m"].to_numpy()
    return out


def line_map(
    dynamics: DynamicsResult,
    spark: SparkRateResult | ContactPoints,
    arcs: ArcResult | None = None,
    *,
    bin_m: float = 5.0,
    pantograph: int = 0,
    features: pl.DataFrame | None = None,
    wear: dict | None = None,
) -> LineMap:
    """Sparks (and arcs) per bin of position along the line.

    Parameters
    ----------
    dynamics : DynamicsResult
        The run whose contact force ``spark`` was computed on.
    spark : SparkRateResult or ContactPoints
        :func:`pcspark.spark_rate` of that pantograph's force (``dynamics.contact_total``, the
        sum over the wires; every step of the run, or the steps from the first one on: its
        steps are matched to the run's first ones), or :func:`contact_points` (the sparks and
        arcs of every contact point, summed per bin; ``arcs`` is then taken from it).
    arcs : ArcResult, optional
        ``spark.arcs(...)`` with the run's positions.
    bin_m : float, default 5.0
        Bin width along the line, m.
    pantograph : int, default 0
        Which pantograph of the run.
    features : polars.DataFrame, optional
        :func:`line_features` of the run's catenary, shown in :meth:`LineMap.worst`.
    wear : dict, optional
        Also the energies that wear wire and strip per bin (:func:`pcspark.wear.line_columns`:
        ``friction_j``, ``joule_j``, ``arc_j`` per repetition and per km of travel, and with
        ``wire``/``strip`` coefficients the wear), with these options
        (``friction_coefficient``, ``wire``, ``strip``, ``arc_wire_fraction``, and with ``wire``
        ``section_mm2`` and ``limit_mm2`` for ``passes_until_limit``); needs the arcs.

    Returns
    -------
    LineMap
    """
    bin_m = positive("bin_m", bin_m, "m")
    pantograph = integer("pantograph", pantograph, 0, len(dynamics.stats) - 1)
    points = spark if isinstance(spark, ContactPoints) else ContactPoints([spark], None if arcs is None else [arcs], np.empty(0), np.ones((1, spark.steps), dtype=bool))
    spark = points.sparks[0]
    x = dynamics.contact_total.filter(pl.col("pantograph") == pantograph)["x_m"].to_numpy()
    if spark.steps > x.size:
        raise ShapeError(f"spark has {spark.steps} steps but the run records {x.size} for pantograph {pantograph}")
    x = finite_series("x_m", x[: spark.steps], "m")
    first, index, n_bins = bin_index(x, bin_m)
    steps = np.bincount(index, minlength=n_bins)
    counts = points.spark_counts()
    sparks = np.bincount(index, weights=counts, minlength=n_bins)
    reps = spark.repetitions
    lo, hi = dynamics.info["window_m"]
    starts = (first + np.arange(n_bins)) * bin_m
    columns = {
        "x_start_m": starts,
        "x_end_m": starts + bin_m,
        "in_window": (starts >= lo - 1e-9) & (starts + bin_m <= hi + 1e-9),
        "steps": steps,
        "eta": sparks / np.maximum(steps, 1) / reps,
        "eta_share": sparks / (x.size * reps),
    }
    if points.arcs is not None:
        parts = [_arc_bins(a, first, bin_m, n_bins, steps, float(dynamics.info["dt_s"])) for a in points.arcs]
        columns.update({k: sum(p[k] for p in parts) for k in parts[0]})
    if wear is not None:
        from .wear import line_columns

        columns.update(line_columns(dynamics, points, pantograph=pantograph, index=index, first=first, bin_m=bin_m, n_bins=n_bins, steps=steps, **wear))
    return LineMap(pl.DataFrame(columns), features if features is not None else pl.DataFrame(schema=_FEATURE_SCHEMA), reps)


def bin_index(x_m: np.ndarray, bin_m: float) -> tuple[int, np.ndarray, int]:
    """The bins of width ``bin_m`` covering positions ``x_m`` (m): the first bin's number
    (bin b covers [b·bin_m, (b+1)·bin_m)), each position's bin counted from it, and the number
    of bins (at most :data:`MAX_BINS`)."""
    extent = float(x_m.max() - x_m.min())
    if extent / bin_m > MAX_BINS:
        raise ParameterError(f"bin_m = {bin_m} m is out of range: allowed [{extent / MAX_BINS:.3g}, inf) m for the run's {extent:.0f} m ({MAX_BINS} bins at most)")
    first = math.floor(x_m.min() / bin_m)
    index = np.floor(x_m / bin_m).astype(np.int64) - first
    return first, index, int(index.max()) + 1


def _arc_bins(arcs: ArcResult, first: int, bin_m: float, n_bins: int, steps: np.ndarray, dt_s: float) -> dict:
    """Arcs, energy and NQ per bin, each arc in the bin where it ignited."""
    e = arcs.events
    index = np.clip(np.floor(e["x_m"].to_numpy() / bin_m).astype(np.int64) - first, 0, n_bins - 1)
    per = lambda w: np.bincount(index, weights=w, minlength=n_bins) / arcs.repetitions  # noqa: E731
    burning_s = per(e["duration_ms"].to_numpy() * 1e-3)
    return {
        "arcs": per(np.ones(e.height)),
        "arc_energy_j": per(e["energy_j"].to_numpy()),
        "nq_pct": 100.0 * burning_s / np.maximum(steps * dt_s, dt_s),
    }


__all__ = ["OUT_OF_REACH_GAP_M", "SURVEY_FAULT_M", "ContactPoints", "LineMap", "bin_index", "contact_points", "line_features", "line_map"]
