"""Sparks and arcs along the line: the spark rate, the arcs and their energy per bin of position
(unfolded, not folded over the span), the line's features (supports, droppers, defects, survey
faults) beside them, the worst places and a summary per kilometre."""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, replace

import numpy as np
import polars as pl

from ._arrays import finite_series, integer, per_step, positive, real
from . import _core
from .arc import DEFAULT_MIN_ARC_S, ArcResult, combine_arcs, run_arcs
from .dynamics import OUT_OF_REACH_GAP_M, DynamicsResult, config_text, line_geometry
from .errors import ParameterError, ShapeError
from .spark import SparkRateResult

#: Most bins of a line map.
MAX_BINS = 10_000_000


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
    series : polars.DataFrame or None
        Per step: ``time_s``, ``x_m``, ``force_n`` (the force summed over the contact points,
        unfiltered), ``in_window`` (for :func:`pcspark.assessment`).
    uplift : polars.DataFrame or None
        ``support_x_m``, ``uplift_max_mm``: the largest uplift of each steady arm (None for a
        record).
    dt_s : float or None
        The step of ``series``, s.
    """

    bins: pl.DataFrame
    features: pl.DataFrame
    repetitions: int
    series: pl.DataFrame | None = None
    uplift: pl.DataFrame | None = None
    dt_s: float | None = None

    def __post_init__(self):
        _check_table("bins", self.bins, ("x_start_m", "x_end_m", "in_window", "steps", "eta"))
        _check_table("features", self.features, tuple(_FEATURE_SCHEMA))
        integer("repetitions", self.repetitions, lo=1)
        if self.series is not None:
            _check_table("series", self.series, ("time_s", "x_m", "force_n", "in_window"))
        if self.uplift is not None:
            _check_table("uplift", self.uplift, ("support_x_m", "uplift_max_mm"))

    def window_summary(self) -> dict:
        """Over the bins in the evaluation window: ``steps``, ``eta`` (sparks over steps ×
        repetitions) and, with arcs, ``arcs`` and ``arc_energy_j`` (per repetition) and
        ``nq_pct``."""
        return _sums(self.bins.filter(pl.col("in_window"))).row(0, named=True)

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
        return _sums(self.bins.with_columns(km=(pl.col("x_start_m") // 1000.0).cast(pl.Int64)), "km")


def _check_table(name: str, table, columns: tuple[str, ...]) -> None:
    """``table`` is a polars DataFrame with ``columns``."""
    if not isinstance(table, pl.DataFrame):
        raise ShapeError(f"{name} must be a polars.DataFrame, got {type(table).__name__}")
    missing = sorted(set(columns) - set(table.columns))
    if missing:
        raise ShapeError(f"{name} lacks column(s) {', '.join(missing)}: give {', '.join(columns)}")


def _sums(b: pl.DataFrame, by: str | None = None) -> pl.DataFrame:
    """Bins summed (per ``by``, or all together): steps, η over them and, with arcs, arcs,
    arc energy and NQ (burning time over the time in them); with wear energies, the friction,
    Joule and arc energy (J per repetition) in them."""
    sums = [pl.col("steps").sum(), (pl.col("eta") * pl.col("steps")).sum().alias("_sparks")]
    if "arcs" in b.columns:
        sums += [pl.col("arcs").sum(), pl.col("arc_energy_j").sum(), (pl.col("nq_pct") * pl.col("steps")).sum().alias("_nq")]
    sums += [pl.col(c).sum() for c in ("friction_j", "joule_j", "arc_j") if c in b.columns]
    out = b.group_by(by, maintain_order=True).agg(sums) if by else b.select(sums)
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
    gaps_m : numpy.ndarray or None
        Per wire and step: the head-to-wire gap the arcs saw, m (None: the contact was F > 0).
    x_m : numpy.ndarray or None
        Per step: the contact position, m.
    dt_s : float or None
        The step of the series, s.
    speed_kmh : float or None
        The train speed, km/h.
    """

    sparks: list
    arcs: list | None
    current_a: np.ndarray
    active: np.ndarray
    gaps_m: np.ndarray | None = None
    x_m: np.ndarray | None = None
    dt_s: float | None = None
    speed_kmh: float | None = None

    @property
    def steps(self) -> int:
        """Steps of the series."""
        return self.sparks[0].steps

    @property
    def repetitions(self) -> int:
        """Monte Carlo repetitions."""
        return self.sparks[0].repetitions

    def spark_counts(self) -> np.ndarray:
        """Sparks per step summed over the repetitions and the contact points."""
        return sum(s.spark_counts() * a for s, a in zip(self.sparks, self.active))

    def sparks_per_repetition(self) -> np.ndarray:
        """Sparks of each repetition summed over the contact points. A point's inactive steps
        (no force, not the contact loss's point) spark in every repetition (F ≤ 0 is a contact
        loss to the kernel), so they are taken off its count."""
        return sum(s.sparks - np.uint64(np.count_nonzero(~a)) for s, a in zip(self.sparks, self.active))

    @property
    def eta(self) -> float:
        """Spark events per step, summed over the contact points (a step where two points spark
        counts twice)."""
        return float(self.sparks_per_repetition().sum() / (self.steps * self.repetitions))

    @property
    def expected_eta(self) -> float:
        """The exact expectation of :attr:`eta` (the points' expectations, less their inactive
        steps)."""
        return float(sum(s.expected_eta - np.count_nonzero(~a) / s.steps for s, a in zip(self.sparks, self.active)))

    def eta_ci(self, level: float = 0.95) -> tuple[float, float]:
        """Confidence interval of :attr:`eta` over the repetitions (as :func:`pcspark.spark_rate`)."""
        return tuple(_core.eta_interval(np.ascontiguousarray(self.sparks_per_repetition(), dtype=np.uint64), self.steps, real("level", level)))

    def arcs_together(self) -> ArcResult | None:
        """The arcs of every point together (:func:`pcspark.arc.combine_arcs`); None without
        arcs."""
        return None if self.arcs is None else combine_arcs(self.arcs)


def contact_points(
    dynamics: DynamicsResult,
    current_a,
    *,
    pantograph: int = 0,
    arcs: bool = True,
    speed_kmh: float,
    window_only: bool = False,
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
        Pantograph current, A (scalar or one per step of the run, or of the evaluation window
        with ``window_only``).
    pantograph : int, default 0
        Which pantograph.
    arcs : bool, default True
        Also run the arc model per point (with that wire's gap; +inf out of reach).
    speed_kmh : float
        Train speed, km/h (for the arc model).
    window_only : bool, default False
        Only the steps in the evaluation window (``in_window``), as the EN 50318 statistics.
    **spark_kwargs
        As :func:`pcspark.spark_rate` (material, repetitions, seed, ...).

    Returns
    -------
    ContactPoints
        While no point touches (a contact loss), the whole current is given to the wire nearest
        the head, where the arc burns.
    """
    _check_run(dynamics)
    pantograph = integer("pantograph", pantograph, 0, len(dynamics.stats) - 1)
    total = dynamics.contact_total.filter(pl.col("pantograph") == pantograph)
    keep = total["in_window"].to_numpy() if window_only else np.ones(total.height, dtype=bool)
    forces = dynamics.wire_forces(pantograph)[:, keep]
    gaps = dynamics.wire_gaps(pantograph)[:, keep]
    total = total.filter(pl.Series(keep))
    return points_of_series(
        forces, gaps, total["x_m"].to_numpy(), per_step("current_a", current_a, forces.shape[1], "A"), dt_s=float(dynamics.info["dt_s"]),
        speed_kmh=speed_kmh, start_s=float(total["time_s"][0]) if total.height else 0.0, arcs=arcs, **spark_kwargs,
    )


def points_of_series(
    forces_n: np.ndarray,
    gaps_m: np.ndarray | None,
    x_m: np.ndarray,
    current_a: np.ndarray,
    *,
    dt_s: float,
    speed_kmh: float,
    start_s: float = 0.0,
    arcs: bool = True,
    arc_current_a: np.ndarray | None = None,
    arc_model=None,
    min_arc_s: float = DEFAULT_MIN_ARC_S,
    **spark_kwargs,
) -> ContactPoints:
    """The spark (and arc) model per contact point of series: ``forces_n`` and ``gaps_m`` of
    shape (points, steps) (N, m; ``gaps_m`` None: the contact is F > 0), ``x_m`` and
    ``current_a`` (A) per step; ``arc_current_a`` the arc model's current where it differs from
    the kernel's (the RMS envelope of an instantaneous series). See :func:`contact_points`."""
    from .spark import spark_rate, split_current

    speed_kmh = positive("speed_kmh", speed_kmh, "km/h")
    if forces_n.shape[1] == 0:
        raise ParameterError("the series has no steps: allowed at least one step (an evaluation window the run does not reach?)")
    probe = spark_rate(forces_n[:, :1].sum(axis=0), np.ones(1), **{**spark_kwargs, "repetitions": 1})
    p = probe.parameters
    fraction = split_current(forces_n, 1.0, p["hardness_pa"], p["rho_strip_ohm_m"], p["rho_wire_ohm_m"], n_spots=p["spots"].mean, mu=p["mu"])
    active = forces_n > 0.0
    lost = np.flatnonzero(~active.any(axis=0))
    # While no point touches, the current is the arc's: on the wire nearest the head.
    nearest = np.argmin(gaps_m, axis=0)[lost] if gaps_m is not None else np.zeros(lost.size, dtype=np.int64)
    fraction[nearest, lost] = 1.0
    active[nearest, lost] = True
    arc_current_a = current_a if arc_current_a is None else arc_current_a
    sparks, arc_runs = [], [] if arcs else None
    for w in range(forces_n.shape[0]):
        r = spark_rate(forces_n[w], fraction[w] * current_a, **spark_kwargs)
        sparks.append(r)
        if arcs:
            arc_runs.append(run_arcs(
                r._model, forces_n[w], fraction[w] * arc_current_a, dt_s=dt_s, speed_kmh=speed_kmh,
                gap_m=None if gaps_m is None else gaps_m[w], position_m=x_m, start_s=start_s, model=arc_model,
                repetitions=r.repetitions, seed=r.seed, first_repetition=r.first_repetition, min_arc_s=min_arc_s,
            ))
    return ContactPoints(sparks, arc_runs, fraction * current_a, active, gaps_m, x_m, float(dt_s), speed_kmh)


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
        With the run's force per step and the steady arms' uplift, for :func:`pcspark.assessment`.
    """
    _check_run(dynamics)
    pantograph = integer("pantograph", pantograph, 0, len(dynamics.stats) - 1)
    points = _as_points(spark, arcs)
    total = dynamics.contact_total.filter(pl.col("pantograph") == pantograph)
    if points.steps > total.height:
        raise ShapeError(f"spark has {points.steps} steps but the run records {total.height} for pantograph {pantograph}")
    series = total.head(points.steps).select("time_s", "x_m", "force_n", "in_window")
    uplift = dynamics.supports.group_by("support_x_m", maintain_order=True).agg(uplift_max_mm=1e3 * pl.col("uplift_m").max())
    dt_s = float(dynamics.info["dt_s"])
    if points.x_m is None:  # a run on the summed force: its series are the run's
        k = points.steps
        gaps = total["gap_m"].to_numpy()[None, :k] if len(points.sparks) == 1 else dynamics.wire_gaps(pantograph)[:, :k]
        points = replace(points, gaps_m=gaps, x_m=series["x_m"].to_numpy(), dt_s=dt_s, speed_kmh=3.6 * float(dynamics.info["speed_m_s"]))
    return map_of_series(series, points, dt_s=dt_s, bin_m=bin_m, features=features, uplift=uplift, window_m=tuple(dynamics.info["window_m"]), wear=wear)


def _check_run(dynamics) -> None:
    if not isinstance(dynamics, DynamicsResult):
        raise ShapeError(f"dynamics must be a pcspark.DynamicsResult (pcspark.simulate), got {type(dynamics).__name__}")


def _as_points(spark, arcs) -> ContactPoints:
    """``spark`` (and ``arcs``) as contact points (one point: a run on the summed force)."""
    if isinstance(spark, ContactPoints):
        return spark
    if not isinstance(spark, SparkRateResult):
        raise ShapeError(f"spark must be a pcspark.SparkRateResult or ContactPoints, got {type(spark).__name__}")
    if arcs is not None and not isinstance(arcs, ArcResult):
        raise ShapeError(f"arcs must be a pcspark.ArcResult or None, got {type(arcs).__name__}")
    return ContactPoints([spark], None if arcs is None else [arcs], np.empty(0), np.ones((1, spark.steps), dtype=bool))


def map_of_series(
    series: pl.DataFrame,
    points: ContactPoints,
    *,
    dt_s: float,
    bin_m: float = 5.0,
    features: pl.DataFrame | None = None,
    uplift: pl.DataFrame | None = None,
    window_m: tuple[float, float] | None = None,
    wear: dict | None = None,
) -> LineMap:
    """The line map of a series (a run's window, a whole run or an inspection record).

    Parameters
    ----------
    series : polars.DataFrame
        Per step of ``points``: ``time_s``, ``x_m`` (m), ``force_n`` (the force summed over the
        contact points, N), ``in_window``.
    points : ContactPoints
        The spark and arc models per contact point over these steps.
    dt_s : float
        The step, s.
    bin_m, features
        As :func:`line_map`.
    uplift : polars.DataFrame, optional
        ``support_x_m``, ``uplift_max_mm``: the largest uplift of each steady arm.
    window_m : tuple of float, optional
        The evaluation window, m: a bin is ``in_window`` when it lies inside it (None: every
        bin, as for a record).
    wear : dict, optional
        The wear energies (and wear) per bin, as :func:`line_map`.
    """
    bin_m = positive("bin_m", bin_m, "m")
    x = finite_series("x_m", series["x_m"].to_numpy(), "m")
    first, index, n_bins = bin_index(x, bin_m)
    steps = np.bincount(index, minlength=n_bins)
    sparks = np.bincount(index, weights=points.spark_counts(), minlength=n_bins)
    reps = points.repetitions
    starts = (first + np.arange(n_bins)) * bin_m
    columns = {
        "x_start_m": starts,
        "x_end_m": starts + bin_m,
        "in_window": np.full(n_bins, True) if window_m is None else (starts >= window_m[0] - 1e-9) & (starts + bin_m <= window_m[1] + 1e-9),
        "steps": steps,
        "eta": sparks / np.maximum(steps, 1) / reps,
        "eta_share": sparks / (x.size * reps),
    }
    if points.arcs is not None:
        parts = [_arc_bins(a, first, bin_m, n_bins, steps, dt_s) for a in points.arcs]
        columns.update({k: sum(p[k] for p in parts) for k in parts[0]})
    if wear is not None:
        from .wear import line_columns

        columns.update(line_columns(points, index=index, first=first, bin_m=bin_m, n_bins=n_bins, steps=steps, **wear))
    features = features if features is not None else pl.DataFrame(schema=_FEATURE_SCHEMA)
    return LineMap(pl.DataFrame(columns), features, reps, series.select("time_s", "x_m", "force_n", "in_window"), uplift, float(dt_s))


def record_map(
    record: pl.DataFrame,
    current_a=None,
    *,
    speed_kmh: float | None = None,
    bin_m: float = 5.0,
    features: pl.DataFrame | None = None,
    arcs: bool = True,
    wear: dict | None = None,
    **spark_kwargs,
) -> LineMap:
    """The line map of an inspection record (:func:`pcspark.read_record`): the spark and arc
    models on the measured force as one contact point, every step in the window.

    Parameters
    ----------
    record : polars.DataFrame
        ``time_s`` (uniform step), ``x_m``, ``force_n``; optional ``current_a``, ``speed_kmh``,
        ``gap_m``.
    current_a : float or array_like, optional
        Pantograph current, A (scalar or one per row); default: the record's ``current_a``.
    speed_kmh : float, optional
        Train speed, km/h; default: the mean of the record's ``speed_kmh``.
    bin_m, features
        As :func:`line_map`.
    arcs : bool, default True
        Also run the arc model.
    wear : dict, optional
        The wear energies (and wear) per bin, as :func:`line_map`.
    **spark_kwargs
        As :func:`pcspark.spark_rate`.
    """
    if not isinstance(record, pl.DataFrame):
        raise ShapeError(f"record must be a polars.DataFrame (pcspark.read_record), got {type(record).__name__}")
    missing = [c for c in ("time_s", "x_m", "force_n") if c not in record.columns]
    if missing:
        raise ShapeError(f"record has no column {', '.join(missing)}: give time_s, x_m, force_n (pcspark.read_record)")
    if current_a is None:
        if "current_a" not in record.columns:
            raise ParameterError("current_a is required: the record has no current_a column")
        current_a = record["current_a"].to_numpy()
    if speed_kmh is None:
        if "speed_kmh" not in record.columns:
            raise ParameterError("speed_kmh is required: the record has no speed_kmh column")
        speed_kmh = float(record["speed_kmh"].mean())
    t = finite_series("time_s", record["time_s"].to_numpy(), "s")
    if t.size < 2:
        raise ShapeError(f"record has {t.size} rows: allowed at least 2")
    dt_s = float((t[-1] - t[0]) / (t.size - 1))
    force = finite_series("force_n", record["force_n"].to_numpy(), "N")
    gaps = finite_series("gap_m", record["gap_m"].to_numpy(), "m")[None, :] if "gap_m" in record.columns else None
    x = record["x_m"].to_numpy()
    points = points_of_series(force[None, :], gaps, x, per_step("current_a", current_a, t.size, "A"), dt_s=dt_s, speed_kmh=speed_kmh, start_s=float(t[0]), arcs=arcs, **spark_kwargs)
    series = record.select("time_s", "x_m", "force_n").with_columns(in_window=pl.lit(True))
    return map_of_series(series, points, dt_s=dt_s, bin_m=bin_m, features=features, wear=wear)


def run_record(dynamics: DynamicsResult, current_a=None, *, pantograph: int = 0, window_only: bool = True) -> pl.DataFrame:
    """A run as an inspection record (:func:`pcspark.read_record`'s columns): ``time_s``, ``x_m``,
    ``force_n`` (summed over the wires), ``gap_m`` and, with ``current_a`` (A, scalar or one per
    step of the run), ``current_a``; with ``window_only`` the steps in the evaluation window."""
    _check_run(dynamics)
    pantograph = integer("pantograph", pantograph, 0, len(dynamics.stats) - 1)
    c = dynamics.contact_total.filter(pl.col("pantograph") == pantograph)
    if current_a is not None:
        c = c.with_columns(current_a=pl.Series(per_step("current_a", current_a, c.height, "A")))
    if window_only:
        c = c.filter(pl.col("in_window"))
    return c.select("time_s", "x_m", "force_n", "gap_m", *(["current_a"] if current_a is not None else []))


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


__all__ = ["OUT_OF_REACH_GAP_M", "SURVEY_FAULT_M", "ContactPoints", "LineMap", "bin_index", "contact_points", "line_features", "line_map", "map_of_series", "points_of_series", "record_map", "run_record"]
