"""Current-collection assessment of a run, a line map or an inspection record against the
EN 50367 / TSI ENE criteria: the mean contact force F_m against its target range for the speed
and supply system, σ ≤ 0.3 F_m, the statistical minimum F_m − 3σ > 0, the largest force, the
percentage of arcing NQ, the contact loss and the steady arms' uplift.

The standards are not available to us: every default limit names where it was read and is
tagged as in ``shared/reference/wear.md`` ([memory]: not confirmed by a source found, a flagged
assumption). Every limit is a parameter of :class:`AssessmentLimits`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import math

import numpy as np
import polars as pl

from ._arrays import positive, real
from .arc import SPEED_RANGE_KMH
from .dynamics import DynamicsResult, low_pass
from .errors import ParameterError, ShapeError
from .linemap import LineMap

#: Supply systems and their F_m target curves a·v² + b (v in km/h, N): (a_upper, b_upper,
#: a_lower, b_lower); None where no source for the lower curve was found.
FM_CURVES = {
    "ac": (0.00097, 70.0, 0.00047, 60.0),
    "dc3kv": (0.00228, 90.0, None, None),
    "dc1.5kv": (0.00112, 70.0, None, None),
}

#: Where the F_m curves were read.
FM_SOURCE = "EN 50367 / TSI ENE 4.2.11, F_m target curves [memory]"

#: The EN 50318 / EN 50367 low-pass of the force statistics, Hz.
FILTER_HZ = 20.0

_SCHEMA = {
    "criterion": pl.Utf8, "value": pl.Float64, "limit": pl.Utf8, "limit_low": pl.Float64,
    "limit_high": pl.Float64, "unit": pl.Utf8, "verdict": pl.Utf8, "source": pl.Utf8,
}


@dataclass(frozen=True)
class AssessmentLimits:
    """The limits of :func:`assessment`; None takes the default for the speed and supply.

    Attributes
    ----------
    supply : str
        ``ac`` (25 kV / 15 kV AC), ``dc3kv`` or ``dc1.5kv``: which F_m curve and NQ limit.
    mean_force_n : tuple of float or None
        The target range of F_m, N (default: the curves of :data:`FM_CURVES` at the speed).
    std_ratio : float
        Largest σ / F_m (TSI ENE 4.2.12, 0.3 [memory]).
    max_force_n : float or None
        Largest force, N (default 350 N above 200 km/h, 300 N up to it: EN 50119 [memory]).
    nq_pct : float or None
        Largest NQ, % (default 0.2 % AC, 0.1 % DC: EN 50367 / TSI ENE 4.2.12 [memory]).
    contact_loss_pct : float or None
        Largest contact loss, % (no default: no standard limit found; reported only).
    uplift_mm : float or None
        Largest steady-arm uplift, mm (no default: the line's design value, e.g. half the
        space left for the arm's uplift (TSI ENE: space for 2·S0); reported only without it).
    """

    supply: str = "ac"
    mean_force_n: tuple[float, float] | None = None
    std_ratio: float = 0.3
    max_force_n: float | None = None
    nq_pct: float | None = None
    contact_loss_pct: float | None = None
    uplift_mm: float | None = None

    def checked(self, speed_kmh: float) -> AssessmentLimits:
        """The limits with the defaults for ``speed_kmh`` filled in, every value checked."""
        if not isinstance(self.supply, str) or self.supply not in FM_CURVES:
            raise ParameterError(f"supply = {self.supply!r} is not one of {', '.join(FM_CURVES)}")
        a_hi, b_hi, a_lo, b_lo = FM_CURVES[self.supply]
        v2 = speed_kmh * speed_kmh
        fm = self.mean_force_n
        if fm is None:
            fm = (a_lo * v2 + b_lo if a_lo is not None else 0.0, a_hi * v2 + b_hi)
        if isinstance(fm, (str, bytes, dict)) or not hasattr(fm, "__len__") or len(fm) != 2:
            raise ShapeError(f"mean_force_n must be a pair (low, high) of forces in N, got {type(fm).__name__} {fm!r:.60}")
        fm = (_non_negative("mean_force_n[0]", fm[0], "N"), _non_negative("mean_force_n[1]", fm[1], "N"))
        if not fm[0] <= fm[1]:
            raise ParameterError(f"mean_force_n = {fm} N is out of range: allowed 0 <= low <= high N")
        optional = {
            "max_force_n": (self.max_force_n, 350.0 if speed_kmh > 200.0 else 300.0, "N"),
            "nq_pct": (self.nq_pct, 0.2 if self.supply == "ac" else 0.1, "%"),
            "contact_loss_pct": (self.contact_loss_pct, None, "%"),
            "uplift_mm": (self.uplift_mm, None, "mm"),
        }
        filled = {k: None if (v if v is not None else d) is None else positive(k, v if v is not None else d, unit) for k, (v, d, unit) in optional.items()}
        return replace(self, mean_force_n=fm, std_ratio=positive("std_ratio", self.std_ratio, "-"), **filled)


@dataclass(frozen=True)
class _Measures:
    """What is judged: F_m, σ, the largest force (N, 0–20 Hz), contact loss (%), NQ (%, None:
    not computed), the largest steady-arm uplift (mm, None: not measured)."""

    mean_n: float
    std_n: float
    max_n: float
    contact_loss_pct: float
    nq_pct: float | None
    uplift_mm: float | None


def assessment(source, *, speed_kmh: float | None = None, limits: AssessmentLimits | None = None, nq_pct: float | None = None, per_km: bool = False) -> pl.DataFrame:
    """Judge the current collection of a run, a line map or a record by EN 50367 / TSI ENE.

    Parameters
    ----------
    source : DynamicsResult or LineMap
        A run (its EN 50318 statistics of the leading pantograph in the evaluation window), or
        a line map (:func:`pcspark.linemap.line_map`, :func:`pcspark.linemap.record_map`): its
        force filtered 0–20 Hz over the bins in the window, its NQ, its steady arms' uplift.
    speed_kmh : float, optional
        Train speed, km/h (for a run: its own speed by default; required for a map).
    limits : AssessmentLimits, optional
        The limits (default: the sources' for the speed, AC).
    nq_pct : float, optional
        NQ of a run, % (a map holds its own); without it NQ is not judged.
    per_km : bool, default False
        For a map: one assessment per kilometre of the window (column ``km``).

    Returns
    -------
    polars.DataFrame
        ``criterion``, ``value``, ``limit`` (as text), ``limit_low``, ``limit_high``, ``unit``,
        ``verdict`` (``pass``, ``fail``, or ``info`` where no limit is given or the value is not
        known), ``source``; with ``per_km`` a leading ``km``.
    """
    limits = AssessmentLimits() if limits is None else limits
    if not isinstance(limits, AssessmentLimits):
        raise ShapeError(f"limits must be a pcspark.AssessmentLimits, got {type(limits).__name__}")
    if not isinstance(per_km, bool):
        raise ShapeError(f"per_km must be True or False, got {type(per_km).__name__} {per_km!r:.60}")
    if isinstance(source, DynamicsResult):
        if per_km:
            raise ParameterError("per_km = True needs a line map (pcspark.linemap.line_map of the run)")
        speed = _speed(speed_kmh if speed_kmh is not None else 3.6 * source.info["speed_m_s"])
        nq = None if nq_pct is None else _non_negative("nq_pct", nq_pct, "%")
        return _table(_run_measures(source, nq), limits.checked(speed), _fm_source(limits))
    if isinstance(source, LineMap):
        if speed_kmh is None:
            raise ParameterError(f"speed_kmh is required for a line map: allowed [{SPEED_RANGE_KMH[0]:g}, {SPEED_RANGE_KMH[1]:g}] km/h")
        if nq_pct is not None:
            raise ParameterError(f"nq_pct = {nq_pct!r:.60} applies to a run: a line map holds its own NQ")
        if source.series is None:
            raise ShapeError("the line map holds no force series (build it with pcspark.linemap.line_map or record_map)")
        return _map_table(source, limits.checked(_speed(speed_kmh)), per_km, _fm_source(limits))
    raise ShapeError(f"source must be a pcspark.DynamicsResult or pcspark.linemap.LineMap, got {type(source).__name__}")


def _speed(speed_kmh) -> float:
    """A train speed within the arc model's range, km/h."""
    v = real("speed_kmh", speed_kmh, "km/h")
    if not SPEED_RANGE_KMH[0] <= v <= SPEED_RANGE_KMH[1]:
        raise ParameterError(f"speed_kmh = {v} km/h is out of range: allowed [{SPEED_RANGE_KMH[0]:g}, {SPEED_RANGE_KMH[1]:g}] km/h")
    return v


def _non_negative(name: str, value, unit: str) -> float:
    v = real(name, value, unit)
    if not (math.isfinite(v) and v >= 0.0):
        raise ParameterError(f"{name} = {v} {unit} is out of range: allowed [0, inf) {unit}")
    return v


def _run_measures(run: DynamicsResult, nq_pct: float | None) -> _Measures:
    s = run.stats[0]
    return _Measures(s["mean_n"], s["std_n"], s["max_n"], s["contact_loss_pct"], nq_pct, s["uplift_support_max_mm"])


def _fm_source(limits: AssessmentLimits) -> str:
    """Where the F_m range comes from."""
    if limits.mean_force_n is not None:
        return "user"
    return FM_SOURCE if FM_CURVES.get(limits.supply, (0, 0, None))[2] is not None else FM_SOURCE + "; no lower curve found for DC: 0 N"


def _map_table(m: LineMap, limits: AssessmentLimits, per_km: bool, fm_source: str) -> pl.DataFrame:
    """The assessment of a map's window, or of each of its kilometres."""
    series = m.series.with_columns(filtered_n=pl.Series(low_pass(m.series["force_n"].to_numpy(), FILTER_HZ, 1.0 / m.dt_s)))
    window = series.filter(pl.col("in_window"))
    if window.height == 0:
        raise ParameterError("the line map's evaluation window holds no steps: allowed a window the run reaches")
    if not per_km:
        return _table(_map_measures(m, window, m.bins.filter(pl.col("in_window"))), limits, fm_source)
    km = (window["x_m"] // 1000.0).cast(pl.Int64)
    tables = []
    for k in km.unique(maintain_order=True).to_list():
        bins = m.bins.filter(pl.col("in_window") & ((pl.col("x_start_m") // 1000.0).cast(pl.Int64) == k))
        t = _table(_map_measures(m, window.filter(km == k), bins), limits, fm_source)
        tables.append(t.insert_column(0, pl.Series("km", [k] * t.height, dtype=pl.Int64)))
    return pl.concat(tables)


def _map_measures(m: LineMap, steps: pl.DataFrame, bins: pl.DataFrame) -> _Measures:
    f = steps["filtered_n"].to_numpy()
    nq = None
    if "nq_pct" in bins.columns and bins["steps"].sum() > 0:
        nq = float((bins["nq_pct"] * bins["steps"]).sum() / bins["steps"].sum())
    uplift = None
    if m.uplift is not None and bins.height:
        near = m.uplift.filter(pl.col("support_x_m").is_between(bins["x_start_m"].min() - 1e-9, bins["x_end_m"].max() + 1e-9))
        uplift = float(near["uplift_max_mm"].max()) if near.height else None
    lost = 100.0 * float(np.mean(steps["force_n"].to_numpy() <= 0.0))
    return _Measures(float(f.mean()), float(f.std()), float(f.max()), lost, nq, uplift)


def _row(criterion: str, value: float | None, low: float | None, high: float | None, unit: str, source: str, *, strict_low: bool = False) -> dict:
    """One criterion: ``pass``/``fail`` against [low, high] (``strict_low``: value > low), or
    ``info`` without a limit or a value."""
    judged = value is not None and (low is not None or high is not None)
    ok = judged and (low is None or (value > low if strict_low else value >= low)) and (high is None or value <= high)
    if low is None and high is None:
        limit = "none given"
    elif low is None:
        limit = f"<= {high:g}"
    elif high is None:
        limit = f"{'>' if strict_low else '>='} {low:g}"
    else:
        limit = f"[{low:g}, {high:g}]"
    verdict = "pass" if ok else "fail" if judged else "info"
    return {"criterion": criterion, "value": value, "limit": limit, "limit_low": low, "limit_high": high, "unit": unit, "verdict": verdict, "source": source}


def _table(m: _Measures, limits: AssessmentLimits, fm_source: str) -> pl.DataFrame:
    lo, hi = limits.mean_force_n
    rows = [
        _row("mean contact force F_m", m.mean_n, lo, hi, "N", fm_source),
        _row("standard deviation σ", m.std_n, None, limits.std_ratio * m.mean_n, "N", f"σ <= {limits.std_ratio:g} F_m, TSI ENE 4.2.12 [memory]"),
        _row("statistical minimum F_m - 3σ", m.mean_n - 3.0 * m.std_n, 0.0, None, "N", "EN 50367 [memory]", strict_low=True),
        _row("maximum contact force", m.max_n, None, limits.max_force_n, "N", "EN 50119 / EN 50367 [memory]"),
        _row("percentage of arcing NQ (arcs >= 5 ms)", m.nq_pct, None, limits.nq_pct, "%", "EN 50367 / TSI ENE 4.2.12 [memory]"),
        _row("contact loss", m.contact_loss_pct, None, limits.contact_loss_pct, "%", "user" if limits.contact_loss_pct is not None else "no standard limit found"),
        _row("steady-arm uplift", m.uplift_mm, None, limits.uplift_mm, "mm", "user (the line's design value)" if limits.uplift_mm is not None else "no limit given"),
    ]
    return pl.DataFrame(rows, schema=_SCHEMA)


__all__ = ["AssessmentLimits", "FM_CURVES", "assessment"]
