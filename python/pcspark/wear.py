"""Wear of the contact wire and the strips: the energies dissipated at the contact, per km of
strip travel and per bin of position along the line, a linear wear law on them and its fit to
measured wear.

The energies (docs/wear.md) are those of the Politecnico di Milano heuristic model's three terms
(Bucca & Collina, Wear 266 (2009); Tribology International (2015)):

- friction work W_f = μ_f ∫ F·v dt while the strip presses on the wire;
- Joule heat in the contact W_J = ∫ i(t)² R_c(t) dt while pressed and no arc burns, R_c the
  paper's constriction resistance of the renewal cell's n a-spots (eq. 1–2, 7–8);
- arc energy W_a = Σ ∫ u_arc |i| dt of the arc model's events (:mod:`pcspark.arc`).

The first two are integrated in the Rust core (``pcspark_core::wear``) on the arc model's time
step, with its cells and current phase, so that they converge as the dynamics step shrinks.

The wear law is k_f·W_f + k_J·W_J + k_a·s·W_a per body, s the share of the arc's heat that goes
into that body. No coefficient is public, so there is no default: without coefficients only the
energies are reported; :func:`fit` estimates them from measured wear.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import polars as pl

from . import _core
from ._arrays import finite_series, integer, limit, positive, real, series
from .arc import ArcModel, ArcResult
from .errors import ParameterError, ShapeError

#: The core's default energy-account parameters (``friction_coefficient``: 0.22, the middle of
#: 0.20–0.24 measured for copper on copper–carbon composite by He et al., Wear 215 (1998)).
WEAR_DEFAULTS: dict = dict(_core.wear_defaults())
DEFAULT_FRICTION_COEFFICIENT: float = WEAR_DEFAULTS["friction_coefficient"]
#: Friction coefficients the core accepts (He et al. measured 0.20–0.38; Ding et al. 2014 0.24–0.37).
FRICTION_RANGE = (0.0, 2.0)
#: Share of an arc's heat taken up by the contact wire (the rest by the strip): an assumption
#: (equal shares), no source gives it; a parameter of the wear law.
DEFAULT_ARC_WIRE_FRACTION = 0.5
#: Bin width along the line, m (as :func:`pcspark.linemap.line_map`).
DEFAULT_BIN_M = 5.0
#: The energy columns, J per km of strip travel.
ENERGY_COLUMNS = ("friction_j_per_km", "joule_j_per_km", "arc_j_per_km")
#: The wear columns of :func:`wear_rates`.
WEAR_COLUMNS = ("wire_wear_mm2_per_100k_passes", "strip_wear_mm_per_10k_km")


@dataclass(frozen=True)
class WearCoefficients:
    """The coefficients of the wear law k_f·W_f + k_J·W_J + k_a·s·W_a of one body (user inputs or
    :func:`fit`'s estimate; none is public).

    For the contact wire the energies are per metre of wire and pass (J/m) and the law gives the
    section lost per pass, mm²: k in mm²·m/J. For a strip they are per km of strip travel (J/km)
    and the law gives the strip's height lost per km, mm/km: k in mm/J.
    """

    k_friction: float
    k_joule: float
    k_arc: float

    def __post_init__(self):
        for name in ("k_friction", "k_joule", "k_arc"):
            v = real(name, getattr(self, name))
            if not (math.isfinite(v) and v >= 0.0):
                raise ParameterError(f"{name} = {v} is out of range: allowed [0, inf)")

    @classmethod
    def of(cls, value, name: str) -> WearCoefficients:
        """A WearCoefficients, or one from a mapping with keys k_friction, k_joule, k_arc."""
        if isinstance(value, cls):
            return value
        if isinstance(value, dict):
            keys = {"k_friction", "k_joule", "k_arc"}
            if set(value) != keys:
                raise ParameterError(f"{name}: expected the keys {', '.join(sorted(keys))}, got {', '.join(sorted(map(str, value)))}")
            return cls(**value)
        raise ShapeError(f"{name} must be a pcspark.wear.WearCoefficients or a mapping, got {type(value).__name__}")

    def rate(self, friction, joule, arc_share_j):
        """k_f·W_f + k_J·W_J + k_a·W_a (W_a the body's share of the arc energy), of arrays or scalars."""
        return self.k_friction * friction + self.k_joule * joule + self.k_arc * arc_share_j


def sample_energies(
    spark,
    arcs: ArcResult,
    *,
    dt_s: float,
    speed_kmh: float,
    friction_coefficient: float = DEFAULT_FRICTION_COEFFICIENT,
    gap_m=None,
    position_m=None,
    start_s: float = 0.0,
    n_threads: int | None = None,
) -> dict:
    """Friction work and Joule heat per sample interval of a spark-rate result's series (J, per
    repetition), for the arcs ``arcs`` of the same series (:meth:`pcspark.SparkRateResult.arcs`
    with the same ``gap_m``, ``position_m`` and ``start_s``).

    Returns
    -------
    dict
        ``friction_j``, ``joule_j`` (arrays, one value per sample), ``duration_s``, ``distance_m``.
    """
    if not isinstance(arcs, ArcResult):
        raise ShapeError(f"arcs must be a pcspark.ArcResult, got {type(arcs).__name__}")
    if arcs.repetitions != spark.repetitions:
        raise ShapeError(f"arcs has {arcs.repetitions} repetitions but spark has {spark.repetitions}: give the arcs of this spark run")
    if n_threads is not None:
        n_threads = integer("n_threads", n_threads, 1, limit("threads"))
    speed = positive("speed_kmh", speed_kmh, "km/h")
    mu_f = real("friction_coefficient", friction_coefficient)
    e = arcs.events
    raw = _core.wear_energies(
        spark._model,
        arcs.model._core,
        spark._force,
        spark._current,
        None if gap_m is None else series("gap_m", gap_m),
        None if position_m is None else series("position_m", position_m),
        e["repetition"].cast(pl.UInt64).to_numpy(),
        e["start_s"].to_numpy(),
        e["duration_ms"].to_numpy() * 1e-3,
        start_s=real("start_s", start_s, "s"),
        dt_s=real("dt_s", dt_s, "s"),
        speed_m_s=speed / 3.6,
        seed=spark.seed,
        first=spark.first_repetition,
        count=spark.repetitions,
        friction_coefficient=mu_f,
        n_threads=n_threads,
    )
    return dict(raw)


def energies(
    spark,
    arcs: ArcResult | None = None,
    *,
    dt_s: float,
    speed_kmh: float,
    friction_coefficient: float = DEFAULT_FRICTION_COEFFICIENT,
    gap_m=None,
    position_m=None,
    start_s: float = 0.0,
    model: ArcModel | None = None,
    bin_m: float | None = DEFAULT_BIN_M,
    n_threads: int | None = None,
) -> pl.DataFrame:
    """The three energies that wear wire and strip, of a spark-rate result's series.

    Parameters
    ----------
    spark : SparkRateResult
        :func:`pcspark.spark_rate` of the contact force and current (its material, a-spot count
        distribution, seed and repetitions are used).
    arcs : ArcResult, optional
        ``spark.arcs(...)`` with the same ``dt_s``, ``speed_kmh``, ``gap_m``, ``position_m`` and
        ``start_s`` (None: run here with ``model``).
    dt_s : float
        Sampling step of the series, s.
    speed_kmh : float
        Train speed, km/h: the strip's sliding speed.
    friction_coefficient : float, default 0.22
        μ_f of strip on wire (He et al. 1998: 0.20–0.24 for Cu on Cu–C composite, 0.38 Cu on Cu).
    gap_m, position_m, start_s
        As :meth:`pcspark.SparkRateResult.arcs`.
    model : ArcModel, optional
        Arc parameters when ``arcs`` is None.
    bin_m : float or None, default 5.0
        Bin width along the line, m, when ``position_m`` is given (None: one row for the whole
        series).
    n_threads : int, optional
        Worker threads (results do not depend on it).

    Returns
    -------
    polars.DataFrame
        Without positions (or bins) one row; with them one row per bin of position (``x_start_m``,
        ``x_end_m``). Columns ``distance_km`` (strip travel, in the bin), ``friction_j``,
        ``joule_j``, ``arc_j`` (J per repetition; each arc in the bin where it ignited) and
        ``friction_j_per_km``, ``joule_j_per_km``, ``arc_j_per_km`` (the same per km of travel;
        0 where there is none).
    """
    if arcs is None:
        arcs = spark.arcs(dt_s=dt_s, speed_kmh=speed_kmh, gap_m=gap_m, position_m=position_m, start_s=start_s, model=model, n_threads=n_threads)
    raw = sample_energies(spark, arcs, dt_s=dt_s, speed_kmh=speed_kmh, friction_coefficient=friction_coefficient, gap_m=gap_m, position_m=position_m, start_s=start_s, n_threads=n_threads)
    km_per_sample = float(dt_s) * float(speed_kmh) / 3.6 / 1e3
    if position_m is None or bin_m is None:
        arc_j = float(arcs.events["energy_j"].sum()) / arcs.repetitions
        row = {"distance_km": [raw["distance_m"] / 1e3], "friction_j": [float(raw["friction_j"].sum())], "joule_j": [float(raw["joule_j"].sum())], "arc_j": [arc_j]}
        return _per_km(pl.DataFrame(row))
    from .linemap import bin_index

    bin_m = positive("bin_m", bin_m, "m")
    x = series("position_m", position_m)
    first, index, n_bins = bin_index(x, bin_m)
    steps = np.bincount(index, minlength=n_bins)
    starts = (first + np.arange(n_bins)) * bin_m
    table = pl.DataFrame({"x_start_m": starts, "x_end_m": starts + bin_m, "distance_km": steps * km_per_sample, **bin_energies(raw, arcs, index, first, bin_m, n_bins)})
    return _per_km(table)


def bin_energies(raw: dict, arcs: ArcResult, index: np.ndarray, first: int, bin_m: float, n_bins: int) -> dict:
    """``friction_j``, ``joule_j`` and ``arc_j`` (J per repetition) per bin: the samples' energies
    (:func:`sample_energies`) by their bin ``index``, each arc in the bin where it ignited."""
    from .linemap import _arc_bins

    per = lambda v: np.bincount(index, weights=v[: index.size], minlength=n_bins)
    steps = np.bincount(index, minlength=n_bins)
    arc = _arc_bins(arcs, first, bin_m, n_bins, steps, 1.0)["arc_energy_j"]
    return {"friction_j": per(raw["friction_j"]), "joule_j": per(raw["joule_j"]), "arc_j": arc}


def _per_km(table: pl.DataFrame) -> pl.DataFrame:
    """The energies per km of travel (0 where there is none)."""
    km = pl.col("distance_km")
    return table.with_columns(
        [pl.when(km > 0.0).then(pl.col(c) / km).otherwise(0.0).alias(f"{c}_per_km") for c in ("friction_j", "joule_j", "arc_j")]
    )


def line_columns(points, *, index: np.ndarray, first: int, bin_m: float, n_bins: int, steps: np.ndarray, **options) -> dict:
    """The energy (and, with coefficients, wear) columns of a line map's bins
    (:func:`pcspark.linemap.line_map` with ``wear=``): per contact point of ``points``
    (:class:`pcspark.linemap.ContactPoints`), summed per bin.

    ``options``: ``friction_coefficient``; for :func:`wear_rates` ``wire``, ``strip``,
    ``arc_wire_fraction``; with ``wire``, ``section_mm2`` and ``limit_mm2`` for
    :func:`passes_until` (column ``passes_until_limit``, null where the wire does not wear).
    """
    known = ("arc_wire_fraction", "friction_coefficient", "limit_mm2", "section_mm2", "strip", "wire")
    unknown = set(options) - set(known)
    if unknown:
        raise ParameterError(f"wear: unknown option(s) {', '.join(sorted(map(str, unknown)))}; known: {', '.join(known)}")
    passes = [k for k in ("section_mm2", "limit_mm2") if k in options]
    if passes and (len(passes) < 2 or options.get("wire") is None):
        raise ParameterError("wear: passes until a section limit need wire, section_mm2 and limit_mm2 together")
    if points.arcs is None:
        raise ParameterError("wear needs the arcs: give line_map the arcs (or contact_points(..., arcs=True))")
    mu_f = options.get("friction_coefficient", DEFAULT_FRICTION_COEFFICIENT)
    x, dt, speed_kmh = points.x_m, float(points.dt_s), float(points.speed_kmh)
    gaps = points.gaps_m if points.gaps_m is not None else [None] * len(points.sparks)
    cols = {"friction_j": 0.0, "joule_j": 0.0, "arc_j": 0.0}
    for spark, arcs, gap in zip(points.sparks, points.arcs, gaps):
        raw = sample_energies(spark, arcs, dt_s=dt, speed_kmh=speed_kmh, friction_coefficient=mu_f, gap_m=gap, position_m=x)
        for c, v in bin_energies(raw, arcs, index, first, bin_m, n_bins).items():
            cols[c] = cols[c] + v
    table = _per_km(pl.DataFrame({"distance_km": steps * dt * speed_kmh / 3.6 / 1e3, **cols}))
    table = wear_rates(table, wire=options.get("wire"), strip=options.get("strip"), arc_wire_fraction=options.get("arc_wire_fraction", DEFAULT_ARC_WIRE_FRACTION))
    out = {c: table[c].to_numpy() for c in table.columns if c != "distance_km"}
    if passes:
        rate = out[WEAR_COLUMNS[0]]
        worn = rate > 0.0
        until = np.zeros(rate.size)
        if worn.any():
            until[worn] = passes_until(rate[worn], section_mm2=options["section_mm2"], limit_mm2=options["limit_mm2"])
        out["passes_until_limit"] = pl.Series("passes_until_limit", until).set(pl.Series(~worn), None)
    return out


def wear_rates(
    energies: pl.DataFrame,
    *,
    wire: WearCoefficients | dict | None = None,
    strip: WearCoefficients | dict | None = None,
    arc_wire_fraction: float = DEFAULT_ARC_WIRE_FRACTION,
) -> pl.DataFrame:
    """The wear law on an energies table: ``wire_wear_mm2_per_100k_passes`` (contact-wire section
    lost per 10⁵ passes, mm², with the energies per metre of wire and pass, J/km ÷ 1000) and
    ``strip_wear_mm_per_10k_km`` (strip height lost per 10⁴ km, mm), each only when its
    coefficients are given (none is public).

    Parameters
    ----------
    energies : polars.DataFrame
        With the columns :data:`ENERGY_COLUMNS` (:func:`energies`).
    wire, strip : WearCoefficients or mapping, optional
        Coefficients of the contact wire (mm²·m/J) and of the strip (mm/J).
    arc_wire_fraction : float, default 0.5
        Share s of the arc's heat taken up by the wire (1 − s by the strip): an assumption.
    """
    s = real("arc_wire_fraction", arc_wire_fraction)
    if not 0.0 <= s <= 1.0:
        raise ParameterError(f"arc_wire_fraction = {s} is out of range: allowed [0, 1]")
    missing = [c for c in ENERGY_COLUMNS if c not in energies.columns]
    if missing:
        raise ParameterError(f"energies: missing column(s) {', '.join(missing)}")
    f, j, a = (pl.col(c) for c in ENERGY_COLUMNS)
    out = []
    if wire is not None:
        k = WearCoefficients.of(wire, "wire")
        out.append((1e5 * k.rate(f, j, s * a) / 1e3).alias(WEAR_COLUMNS[0]))
    if strip is not None:
        k = WearCoefficients.of(strip, "strip")
        out.append((1e4 * k.rate(f, j, (1.0 - s) * a)).alias(WEAR_COLUMNS[1]))
    return energies.with_columns(out) if out else energies


#: Largest contact-wire section :func:`passes_until` takes, mm² (wires are 80–150 mm²).
MAX_SECTION_MM2 = 1e4


def passes_until(wire_wear_mm2_per_100k_passes, *, section_mm2: float, limit_mm2: float) -> np.ndarray:
    """Passes until the contact wire's section, ``section_mm2`` now, is worn down to
    ``limit_mm2`` at the wear rate of each place (which must wear: a rate of 0 is an error).

    Parameters
    ----------
    wire_wear_mm2_per_100k_passes : float or array_like
        Section lost per 10⁵ passes, mm² (:func:`wear_rates`).
    section_mm2 : float
        Remaining section now, mm² (e.g. 120 or 150 for a new wire).
    limit_mm2 : float
        Smallest section allowed in service, mm² (the operator's limit), below ``section_mm2``.
    """
    section = positive("section_mm2", section_mm2, "mm^2")
    if section > MAX_SECTION_MM2:
        raise ParameterError(f"section_mm2 = {section} mm^2 is out of range: allowed (0, {MAX_SECTION_MM2:g}] mm^2 (contact wires are 80–150 mm^2)")
    lim = real("limit_mm2", limit_mm2, "mm^2")
    if not 0.0 <= lim < section:
        raise ParameterError(f"limit_mm2 = {lim} mm^2 is out of range: allowed [0, {section}) mm^2 (below section_mm2)")
    rate = finite_series("wire_wear_mm2_per_100k_passes", np.atleast_1d(wire_wear_mm2_per_100k_passes), "mm^2")
    if not np.all(rate > 0.0):
        k = int(np.flatnonzero(~(rate > 0.0))[0])
        raise ParameterError(f"wire_wear_mm2_per_100k_passes[{k}] = {rate[k]} mm^2 is out of range: allowed (0, inf) mm^2 (a place that does not wear never reaches the limit)")
    with np.errstate(over="ignore", divide="ignore"):
        passes = (section - lim) / (rate / 1e5)
    if not np.all(np.isfinite(passes)):
        k = int(np.flatnonzero(~np.isfinite(passes))[0])
        raise ParameterError(f"wire_wear_mm2_per_100k_passes[{k}] = {rate[k]} mm^2 is out of range: so small that the passes overflow")
    return passes


@dataclass(frozen=True)
class WearFit:
    """Outcome of :func:`fit`: non-negative coefficients of the wear law, their standard errors
    (from the least-squares covariance σ²(AᵀA)⁻¹ of the full design, σ² = RSS / (rows − 3)) and
    the residual.

    Attributes
    ----------
    k_friction, k_joule, k_arc : float
        The coefficients, in the measured wear's unit per J/km.
    se_friction, se_joule, se_arc : float
        Their standard errors.
    residual_rms : float
        Root mean square of measured − fitted, in the measured wear's unit.
    rows : int
        Rows fitted.
    at_bound : tuple of str
        The coefficients the non-negativity holds at 0.
    """

    k_friction: float
    k_joule: float
    k_arc: float
    se_friction: float
    se_joule: float
    se_arc: float
    residual_rms: float
    rows: int
    at_bound: tuple

    @property
    def coefficients(self) -> WearCoefficients:
        """The estimate as wear-law coefficients."""
        return WearCoefficients(self.k_friction, self.k_joule, self.k_arc)


#: Largest condition number of the column-scaled design :func:`fit` accepts.
MAX_CONDITION = 1e6


def fit(energies: pl.DataFrame, measured, *, arc_share: float = 1.0) -> WearFit:
    """Estimate the wear law's non-negative coefficients from measured wear (non-negative least
    squares, :func:`scipy.optimize.nnls`).

    Parameters
    ----------
    energies : polars.DataFrame
        One row per bin or per case, with :data:`ENERGY_COLUMNS` (J/km).
    measured : array_like
        The measured wear of each row (any unit: the coefficients are in it per J/km).
    arc_share : float, default 1.0
        Share of the arc energy that wears this body (``arc_wire_fraction`` for the wire), in
        [1e-6, 1].

    Raises
    ------
    ParameterError
        Too few rows (at least 4: one more than the coefficients), non-finite or negative
        energies, non-finite measurements, an energy that is zero in every row, or columns so
        nearly proportional that the coefficients cannot be told apart (condition number of the
        column-scaled design above :data:`MAX_CONDITION`).
    """
    from scipy.optimize import nnls

    if not isinstance(energies, pl.DataFrame):
        raise ShapeError(f"energies must be a polars.DataFrame, got {type(energies).__name__}")
    missing = [c for c in ENERGY_COLUMNS if c not in energies.columns]
    if missing:
        raise ParameterError(f"energies: missing column(s) {', '.join(missing)}")
    share = real("arc_share", arc_share)
    if not 1e-6 <= share <= 1.0:
        raise ParameterError(f"arc_share = {share} is out of range: allowed [1e-6, 1]")
    a = energies.select(ENERGY_COLUMNS).cast(pl.Float64).to_numpy() * np.array([1.0, 1.0, share])
    y = finite_series("measured", measured)
    rows = a.shape[0]
    if y.size != rows:
        raise ShapeError(f"measured has {y.size} values but energies has {rows} rows")
    if rows < 4:
        raise ParameterError(f"energies has {rows} rows: the fit needs at least 4 (one more than its 3 coefficients) for standard errors")
    bad = ~np.isfinite(a) | (a < 0.0)
    if bad.any():
        r, c = np.argwhere(bad)[0]
        raise ParameterError(f"{ENERGY_COLUMNS[c]}[{r}] = {a[r, c]} J/km is out of range: allowed [0, inf) J/km")
    norms = np.linalg.norm(a, axis=0)
    for c in np.flatnonzero(norms == 0.0):
        raise ParameterError(f"{ENERGY_COLUMNS[c]} is 0 in every row: its coefficient cannot be estimated")
    scaled = a / norms
    sv = np.linalg.svd(scaled, compute_uv=False)
    cond = sv[0] / sv[-1] if sv[-1] > 0.0 else math.inf
    if cond > MAX_CONDITION:
        raise ParameterError(
            f"the energy columns are (nearly) collinear: condition number {cond:.3g} of the scaled design, allowed up to {MAX_CONDITION:g}; "
            "vary force, current and speed between rows so that friction, Joule and arc energy do not move together"
        )
    ks, _ = nnls(scaled, y)
    k = ks / norms
    resid = y - a @ k
    sigma2 = float(resid @ resid) / (rows - 3)
    cov = sigma2 * np.linalg.inv(scaled.T @ scaled)
    se = np.sqrt(np.diag(cov)) / norms
    names = ("k_friction", "k_joule", "k_arc")
    return WearFit(
        *map(float, k), *map(float, se), residual_rms=float(np.sqrt(np.mean(resid**2))), rows=rows,
        at_bound=tuple(n for n, v in zip(names, k) if v == 0.0),
    )


__all__ = [
    "DEFAULT_ARC_WIRE_FRACTION",
    "DEFAULT_FRICTION_COEFFICIENT",
    "ENERGY_COLUMNS",
    "WEAR_COLUMNS",
    "WearCoefficients",
    "WearFit",
    "bin_energies",
    "energies",
    "fit",
    "line_columns",
    "passes_until",
    "sample_energies",
    "wear_rates",
]
