"""The spark-discharge model (paper section 2 and Figure 13): spot temperature, contact
resistance, the supply-voltage criterion and the spark rate.

All physics runs in the Rust core (``pcspark._core``); this module normalises arguments, resolves
materials and shapes results.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import polars as pl

from . import _core
from ._arrays import U64_MAX, broadcast, integer, limit, per_step, positive, real, series, text
from .arc import DEFAULT_MIN_ARC_S, ArcModel, ArcResult, run_arcs
from .errors import ParameterError, ShapeError
from .materials import DEFAULT_HARDNESS_BASIS, HARDNESS_BASES, WireMaterial, strip_resistivity, wire_material

DEFAULT_MATERIAL = "paper"
DEFAULT_STRIP = "metal-impregnated-carbon"
_TEMPERATURE_MODELS = ("wiedemann-franz", "kohlrausch")
#: Longest detachment time the supply-voltage criterion accepts, s (core: VoltageCriterion).
MAX_DETACHMENT_S = 1e6


def spot_temperature(
    current_a,
    force_n,
    n_spots,
    hardness_pa,
    rho_strip_ohm_m,
    rho_wire_ohm_m,
    *,
    mu: float = 0.85,
    lorenz: float = 2.54e-8,
    theta0_k: float = 293.15,
    model: str = "wiedemann-franz",
) -> np.ndarray:
    """a-spot temperature θm (eq. 9), broadcasting over every array argument.

    Parameters
    ----------
    current_a : float or array_like
        Current through the contact, A (a magnitude).
    force_n : float or array_like
        Contact force F, N.
    n_spots : float or array_like
        Number of a-spots n sharing the force and the current.
    hardness_pa : float or array_like
        Hardness H of the softer member, Pa (eq. 7).
    rho_strip_ohm_m : float or array_like
        Strip resistivity ρ1, Ω·m.
    rho_wire_ohm_m : float or array_like
        Contact-wire resistivity ρ2, Ω·m.
    mu : float, default 0.85
        Coefficient μ of eq. 7 (elastic–plastic contact), dimensionless.
    lorenz : float, default 2.54e-8
        Lorenz number L, V²/K²: the paper's printed value; the Sommerfeld value is 2.44e-8.
    theta0_k : float, default 293.15
        Bulk temperature θ0, K.
    model : {"wiedemann-franz", "kohlrausch"}
        The Wiedemann–Franz closed form (eq. 9), or the full Kohlrausch relation (eq. 3) with
        the temperature-dependent conductivity and resistivity of copper.

    Returns
    -------
    numpy.ndarray
        Spot temperature θm, K, of the broadcast shape of the array arguments.
    """
    shape, a = broadcast(
        current_a=current_a,
        force_n=force_n,
        n_spots=n_spots,
        hardness_pa=hardness_pa,
        rho_strip_ohm_m=rho_strip_ohm_m,
        rho_wire_ohm_m=rho_wire_ohm_m,
    )
    out = _core.spot_temperature(
        *a.values(), real("mu", mu), real("lorenz", lorenz, "V^2/K^2"), real("theta0_k", theta0_k, "K"),
        text("model", model),
    )
    return out.reshape(shape)


def contact_resistance(
    force_n, n_spots, hardness_pa, rho_strip_ohm_m, rho_wire_ohm_m, *, mu: float = 0.85
) -> np.ndarray:
    """Contact resistance R = (ρ1 + ρ2) / (4 n a) of n parallel a-spots (eq. 2, 7, 8).

    Parameters
    ----------
    force_n : float or array_like
        Contact force F, N.
    n_spots : float or array_like
        Number of a-spots n.
    hardness_pa : float or array_like
        Hardness H of the softer member, Pa.
    rho_strip_ohm_m, rho_wire_ohm_m : float or array_like
        Resistivities ρ1 of the strip and ρ2 of the wire, Ω·m.
    mu : float, default 0.85
        Coefficient μ of eq. 7, dimensionless.

    Returns
    -------
    numpy.ndarray
        Contact resistance R, Ω, of the broadcast shape of the arguments.
    """
    shape, a = broadcast(
        force_n=force_n,
        n_spots=n_spots,
        hardness_pa=hardness_pa,
        rho_strip_ohm_m=rho_strip_ohm_m,
        rho_wire_ohm_m=rho_wire_ohm_m,
    )
    out = _core.contact_resistance(*a.values(), real("mu", mu))
    return out.reshape(shape)


def _point_forces(forces_n) -> np.ndarray:
    """Forces of the contact points as a finite float64 array of shape (points, steps), N."""
    try:
        f = np.atleast_2d(np.asarray(forces_n))
    except ValueError as exc:
        raise ShapeError(f"forces_n must be an array of shape (points, steps): {exc}") from None
    if f.dtype.kind not in "iuf":
        raise ShapeError(f"forces_n must be real numbers of shape (points, steps), got dtype {f.dtype}")
    if f.ndim != 2:
        raise ShapeError(f"forces_n: expected shape (points, steps), got {f.shape}")
    f = f.astype(np.float64)
    bad = np.argwhere(~np.isfinite(f))
    if bad.size:
        i, k = (int(v) for v in bad[0])
        raise ParameterError(f"forces_n[{i}, {k}] = {f[i, k]} N is not finite: allowed finite values in N")
    return f


def split_current(forces_n, current_a, hardness_pa, rho_strip_ohm_m, rho_wire_ohm_m, *, n_spots: float = 11.5, mu: float = 0.85) -> np.ndarray:
    """The pantograph current divided between its contact points by their contact resistances.

    The contact points (one per contact wire touching the head, e.g. through an overlap) are
    parallel paths; each carries I·G_i/ΣG with G_i = 1/R_i, R_i the contact resistance of its
    force (:func:`contact_resistance`, eq. 2, 7, 8: R ∝ 1/√F). A point without force carries
    none; while no point has force the current is 0 (the arc model's business).

    Parameters
    ----------
    forces_n : array_like
        Contact force of each point at each step, N, shape (points, steps)
        (:meth:`pcspark.DynamicsResult.wire_forces`).
    current_a : float or array_like
        Pantograph current, A, scalar or one per step.
    hardness_pa, rho_strip_ohm_m, rho_wire_ohm_m : float
        As :func:`contact_resistance`.
    n_spots : float, default 11.5
        a-spots per contact point (the mean of the paper's n ~ N(11.5, 1)).
    mu : float, default 0.85
        Coefficient μ of eq. 7.

    Returns
    -------
    numpy.ndarray
        Current of each point at each step, A, shape of ``forces_n``; the columns sum to the
        current where any point has force.
    """
    f = _point_forces(forces_n)
    current = per_step("current_a", current_a, f.shape[1], "A")
    touching = f > 0.0
    conductance = np.zeros_like(f)
    if touching.any():
        try:
            r = contact_resistance(f[touching], n_spots, hardness_pa, rho_strip_ohm_m, rho_wire_ohm_m, mu=mu)
        except ParameterError as exc:
            # contact_resistance names the forces of the touching points "force_n".
            raise ParameterError(f"forces_n (the touching points' forces, in order): {exc}") from None
        if not (np.isfinite(r).all() and (r > 0.0).all()):
            raise ParameterError(
                f"the contact resistance of hardness_pa = {hardness_pa!r:.40}, rho_strip_ohm_m = {rho_strip_ohm_m!r:.40}, "
                f"rho_wire_ohm_m = {rho_wire_ohm_m!r:.40}, n_spots = {n_spots!r:.40} is not a positive finite value "
                f"in Ω at some force: allowed inputs that give 0 < R < inf Ω"
            )
        conductance[touching] = 1.0 / r
    total = conductance.sum(axis=0)
    share = np.divide(conductance, total, out=np.zeros_like(f), where=total > 0.0)
    return share * current


@dataclass(frozen=True)
class VoltageMargin:
    """The supply-voltage criterion of eq. 10 over one cycle: the result of :func:`voltage_margin`.

    Attributes
    ----------
    t0_s : numpy.ndarray
        Instants of detachment t0 over one cycle, s.
    voltage_v : numpy.ndarray
        Largest supply-voltage change ΔU_m(t0) over the detachment, V.
    min_voltage_v : float
        Smallest ΔU_m over the cycle, V.
    min_t0_s : float
        The t0 of that minimum, s.
    detachment_s : float
        Detachment time Δt, s.
    breakdown_v : float
        Spark breakdown voltage compared with, V.
    """

    t0_s: np.ndarray
    voltage_v: np.ndarray
    min_voltage_v: float
    min_t0_s: float
    detachment_s: float
    breakdown_v: float

    @property
    def sparks_possible(self) -> bool:
        """True when even the smallest ΔU_m exceeds the breakdown voltage."""
        return self.min_voltage_v >= self.breakdown_v


def detachment_time(speed_kmh: float, contact_width_m: float = 0.025) -> float:
    """Detachment time Δt = l0 / v of the strip from the wire (paper §2.2).

    Parameters
    ----------
    speed_kmh : float
        Train speed v, km/h (> 0).
    contact_width_m : float, default 0.025
        Actual contact width l0 of the strip on the wire, m.

    Returns
    -------
    float
        Δt, s.
    """
    v = positive("speed_kmh", speed_kmh, "km/h")
    dt = positive("contact_width_m", contact_width_m, "m") * 3.6 / v
    # The core's bound on Δt starts at the smallest normal float (a subnormal Δt loses its digits).
    if not (math.isfinite(dt) and sys.float_info.min <= dt <= MAX_DETACHMENT_S):
        raise ParameterError(
            f"speed_kmh = {v} km/h with contact_width_m = {contact_width_m} m gives a detachment time"
            f" of {dt} s: allowed [{sys.float_info.min:g}, {MAX_DETACHMENT_S:g}] s"
        )
    return dt


def voltage_margin(
    *,
    speed_kmh: float = 300.0,
    contact_width_m: float = 0.025,
    detachment_s: float | None = None,
    amplitude_v: float = 27.5e3,
    frequency_hz: float = 50.0,
    breakdown_v: float = 20.0,
    n_points: int = 2000,
) -> VoltageMargin:
    """The supply-voltage criterion of eq. 10 over one cycle (paper Figure 8).

    A detachment can spark when the change of the supply voltage over the detachment time Δt
    exceeds the breakdown voltage; if even the smallest change over the cycle does, every
    detachment can.

    Parameters
    ----------
    speed_kmh : float, default 300
        Train speed, km/h; with ``contact_width_m`` it gives Δt (:func:`detachment_time`).
    contact_width_m : float, default 0.025
        Actual contact width l0, m.
    detachment_s : float, optional
        Δt, s, given directly instead of from the speed and the width.
    amplitude_v : float, default 27500
        Sine amplitude U_m, V. The paper uses the line's nominal 27.5 kV (its Figure 8, minimum
        ≈ 21 V); the physical peak is √2 higher.
    frequency_hz : float, default 50
        Supply frequency, Hz, within [1e-3, 1e6].
    breakdown_v : float, default 20
        Spark breakdown voltage, V (10–20 V in the paper's ref. 27).
    n_points : int, default 2000
        Instants t0 over the cycle.

    Returns
    -------
    VoltageMargin
        ΔU_m(t0), its minimum and ``sparks_possible``.
    """
    dt = detachment_time(speed_kmh, contact_width_m) if detachment_s is None else real("detachment_s", detachment_s, "s")
    n = integer("n_points", n_points, 2, limit("voltage_points"))
    f = real("frequency_hz", frequency_hz, "Hz")
    if not 1e-3 <= f <= 1e6:
        raise ParameterError(f"frequency_hz = {f} Hz is out of range: allowed [0.001, 1e6] Hz")
    omega = 2.0 * math.pi * f
    breakdown_v = real("breakdown_v", breakdown_v, "V")
    if not (math.isfinite(breakdown_v) and breakdown_v >= 0):
        raise ParameterError(f"breakdown_v = {breakdown_v} V is out of range: allowed [0, inf) V")
    d = _core.voltage_margin(real("amplitude_v", amplitude_v, "V"), omega, dt, n)
    return VoltageMargin(
        t0_s=d["t0_s"],
        voltage_v=d["voltage_v"],
        min_voltage_v=d["min_voltage_v"],
        min_t0_s=d["min_t0_s"],
        detachment_s=dt,
        breakdown_v=breakdown_v,
    )


@dataclass(frozen=True)
class SpotCounts:
    """Distribution of the a-spot count n (eq. 15): N(mean, std) rounded to the nearest integer
    and clamped to [minimum, maximum] (the paper: N(11.5, 1) within [3, 20]).

    Attributes
    ----------
    mean, std : float
        Mean and standard deviation of the normal distribution, a-spots.
    minimum, maximum : int
        Bounds of the count, a-spots.
    """

    mean: float = 11.5
    std: float = 1.0
    minimum: int = 3
    maximum: int = 20


def _resolve_pair(material, strip, hardness_pa, rho_strip_ohm_m, rho_wire_ohm_m, boiling_k, hardness_basis):
    if material is None:
        material = DEFAULT_MATERIAL
    if isinstance(material, WireMaterial):
        wire = material  # given by its H: the basis does not apply, but must still be a basis
        if text("hardness_basis", hardness_basis).lower() not in HARDNESS_BASES:
            raise ParameterError(
                f"hardness_basis = {hardness_basis!r} is not one of {', '.join(HARDNESS_BASES)}"
            )
    else:
        wire = wire_material(text("material", material), hardness_basis)
    strip = DEFAULT_STRIP if strip is None else text("strip", strip)
    rho1 = strip_resistivity(strip) if rho_strip_ohm_m is None else rho_strip_ohm_m
    pick = lambda given, own: own if given is None else given  # noqa: E731
    return {
        "hardness_pa": real("hardness_pa", pick(hardness_pa, wire.hardness_pa), "Pa"),
        "rho_strip_ohm_m": real("rho_strip_ohm_m", rho1, "ohm*m"),
        "rho_wire_ohm_m": real("rho_wire_ohm_m", pick(rho_wire_ohm_m, wire.resistivity_ohm_m), "ohm*m"),
        "boiling_k": real("boiling_k", pick(boiling_k, wire.boiling_k), "K"),
        "material": wire.name,
        "hardness_basis": "given" if hardness_pa is not None else wire.hardness_basis,
    }


def _spot_counts(spots) -> dict:
    if not isinstance(spots, SpotCounts):
        raise ShapeError(f"spots must be a pcspark.SpotCounts, got {type(spots).__name__} {spots!r:.60}")
    return {
        "spot_mean": real("spots.mean", spots.mean),
        "spot_std": real("spots.std", spots.std),
        "spot_min": integer("spots.minimum", spots.minimum, 0, 2**32 - 1),
        "spot_max": integer("spots.maximum", spots.maximum, 0, 2**32 - 1),
    }


@dataclass(frozen=True)
class SparkRateResult:
    """Outcome of :func:`spark_rate`.

    Attributes
    ----------
    eta : float
        Monte Carlo mean spark rate η = p / k over the repetitions (eq. 16), dimensionless.
    eta_per_repetition : numpy.ndarray
        η of each repetition.
    eta_ci : tuple of float
        Two-sided confidence interval of ``eta`` at the requested level (Student t over the
        repetitions; Wilson for a single one).
    expected_eta : float
        The exact expectation Σ P_k / k, without sampling noise.
    eta_std_single : float
        Standard deviation of a single repetition's η.
    contact_loss_fraction : float
        Share of the steps with F ≤ 0 (loss of contact, counted as sparks).
    steps : int
        Number of steps k of the series.
    sparks : numpy.ndarray
        Sparking steps p of each repetition.
    seed : int
        The random seed; repetition r draws from the stream (seed, r).
    first_repetition : int
        Index of the first repetition.
    parameters : dict
        The resolved spark-model parameters (``hardness_pa``, ``rho_strip_ohm_m``, ...).
    """

    eta: float
    eta_per_repetition: np.ndarray
    eta_ci: tuple[float, float]
    expected_eta: float
    eta_std_single: float
    contact_loss_fraction: float
    steps: int
    sparks: np.ndarray
    seed: int
    first_repetition: int
    parameters: dict = field(repr=False)
    _model: object = field(repr=False, compare=False)
    _force: np.ndarray = field(repr=False, compare=False)
    _current: np.ndarray = field(repr=False, compare=False)

    @property
    def repetitions(self) -> int:
        """Number of Monte Carlo repetitions."""
        return len(self.sparks)

    def trace(self, repetition: int | None = None) -> pl.DataFrame:
        """Step-by-step record of one repetition: n(k), θm(k) (null without contact), spark and
        contact-loss flags, exactly the draws the run made."""
        r = self.first_repetition if repetition is None else integer("repetition", repetition)
        t = self._model.trace(self._force, self._current, self.seed, r)
        in_contact = ~t["contact_loss"]
        return pl.DataFrame(
            {
                "step": np.arange(self.steps),
                "force_n": self._force,
                "current_a": self._current,
                "n_spots": t["n_spots"],
                "temperature_k": np.where(in_contact, t["temperature_k"], np.nan),
                "spark": t["spark"],
                "contact_loss": t["contact_loss"],
            }
        ).with_columns(pl.col("temperature_k").fill_nan(None))

    def spark_counts(self) -> np.ndarray:
        """Sparks per step summed over the repetitions: exactly the draws of the run (one
        :meth:`trace` per repetition, without building its table)."""
        counts = np.zeros(self.steps)
        for rep in range(self.repetitions):
            counts += self._model.trace(self._force, self._current, self.seed, self.first_repetition + rep)["spark"]
        return counts

    def spark_events(self, repetition: int | None = None) -> np.ndarray:
        """Indices of the steps that spark in one repetition."""
        return np.flatnonzero(self.trace(repetition)["spark"].to_numpy())

    def arcs(
        self,
        *,
        dt_s: float,
        speed_kmh: float,
        gap_m=None,
        position_m=None,
        start_s: float = 0.0,
        model: ArcModel | None = None,
        min_arc_s: float = DEFAULT_MIN_ARC_S,
        n_threads: int | None = None,
    ) -> ArcResult:
        """The arcs of this run's series by the arc model (:mod:`pcspark.arc`), for the same
        material, seed and repetitions.

        Parameters
        ----------
        dt_s : float
            Sampling step of the series, s.
        speed_kmh : float
            Train speed, km/h: the strip's sliding speed along the wire (renewal of the a-spots,
            re-ignition window).
        gap_m : array or None
            Head-to-wire gap per sample, m (positive in contact loss, negative while pressed; the
            ``gap_m`` column of :attr:`pcspark.DynamicsResult.contact`). None: the contact is
            F > 0 and an open gap has the micro-gap's length.
        position_m : array or None
            Along-track position per sample, m, reported as the arcs' ``x_m``.
        start_s : float
            Time of the first sample, s.
        model : ArcModel or None
            Arc parameters (default :class:`pcspark.ArcModel`).
        min_arc_s : float
            Shortest arc counted in NQ, s.
        n_threads : int or None
            Worker threads (results do not depend on it).
        """
        return run_arcs(
            self._model, self._force, self._current, dt_s=dt_s, speed_kmh=speed_kmh, gap_m=gap_m,
            position_m=position_m, start_s=start_s, model=model, repetitions=self.repetitions,
            seed=self.seed, first_repetition=self.first_repetition, min_arc_s=min_arc_s,
            n_threads=n_threads,
        )

    def to_frame(self) -> pl.DataFrame:
        """One row per repetition: repetition, sparks, eta."""
        reps = np.arange(self.first_repetition, self.first_repetition + self.repetitions)
        return pl.DataFrame(
            {"repetition": reps, "sparks": self.sparks, "eta": self.eta_per_repetition}
        )


def spark_rate(
    force_n,
    current_a,
    *,
    material: str | WireMaterial | None = None,
    strip: str | None = None,
    hardness_pa: float | None = None,
    hardness_basis: str = DEFAULT_HARDNESS_BASIS,
    rho_strip_ohm_m: float | None = None,
    rho_wire_ohm_m: float | None = None,
    boiling_k: float | None = None,
    mu: float = 0.85,
    lorenz: float = 2.54e-8,
    theta0_k: float = 293.15,
    repetitions: int = 1,
    seed: int = 0,
    spots: SpotCounts = SpotCounts(),
    first_repetition: int = 0,
    n_threads: int | None = None,
    level: float = 0.95,
    batch: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> SparkRateResult:
    """Spark rate η = p / k of the series F(k), I(k) (Figure 13, eq. 16).

    At each step the a-spot count is drawn (eq. 15), the spot temperature computed (eq. 9) and
    a spark counted where it reaches the wire's boiling point; F ≤ 0 is a loss of contact and
    counts as a spark (an arc). Repetition r uses the random stream (seed, r), so runs can be
    split into batches and resumed with identical results, bit-identical whatever ``n_threads``.

    Parameters
    ----------
    force_n : array_like
        Contact force F(k), N.
    current_a : array_like
        Current I(k), A, the same length: a magnitude (e.g. the RMS envelope).
    material : str or WireMaterial, optional
        Contact-wire material (``pcspark materials``; default ``"paper"``, the paper's study
        case, H = 360 MPa).
    strip : str, optional
        Strip material (default metal-impregnated carbon, ρ1 = 7e-6 Ω·m).
    hardness_pa : float, optional
        Hardness H, Pa, overriding the material's.
    hardness_basis : {"paper-scaled", "hard-drawn"}
        Which hardness a built-in alloy's H is: 360 MPa × HV / 110 HV of hard-drawn Cu-ETP (the
        default), or 9.807 MPa × HV (see [pcspark.materials][]).
    rho_strip_ohm_m, rho_wire_ohm_m : float, optional
        Resistivities ρ1 of the strip and ρ2 of the wire, Ω·m, overriding the materials'.
    boiling_k : float, optional
        Boiling point θG of the wire, K, overriding the material's.
    mu : float, default 0.85
        Coefficient μ of eq. 7, dimensionless.
    lorenz : float, default 2.54e-8
        Lorenz number L, V²/K² (eq. 6).
    theta0_k : float, default 293.15
        Bulk temperature θ0, K.
    repetitions : int, default 1
        Monte Carlo repetitions.
    seed : int, default 0
        Random seed.
    spots : SpotCounts
        Distribution of the a-spot count (default N(11.5, 1) within [3, 20]).
    first_repetition : int, default 0
        Index of the first repetition (to resume or split a run).
    n_threads : int, optional
        Worker threads (default: all cores).
    level : float, default 0.95
        Confidence level of ``eta_ci``.
    batch : int, optional
        Repetitions per call of the kernel (default: all at once).
    progress : callable, optional
        ``progress(done, total)``, called after each batch.

    Returns
    -------
    SparkRateResult
        η, its interval, the exact expectation and the per-repetition counts.

    Raises
    ------
    ParameterError
        A value out of its range, or series of different lengths.
    ShapeError
        An argument of the wrong type.
    """
    force = series("force_n", force_n)
    current = series("current_a", current_a)
    reps = integer("repetitions", repetitions, 1, limit("repetitions"))
    seed = integer("seed", seed)
    first = integer("first_repetition", first_repetition, 0, U64_MAX - reps)
    if n_threads is not None:
        n_threads = integer("n_threads", n_threads, 1, limit("threads"))
    level = real("level", level)
    if progress is not None and not callable(progress):
        raise ShapeError(f"progress must be callable or None, got {type(progress).__name__}")
    pair = _resolve_pair(
        material, strip, hardness_pa, rho_strip_ohm_m, rho_wire_ohm_m, boiling_k, hardness_basis
    )
    model = _core.SparkModel(
        hardness_pa=pair["hardness_pa"],
        rho_strip_ohm_m=pair["rho_strip_ohm_m"],
        rho_wire_ohm_m=pair["rho_wire_ohm_m"],
        boiling_k=pair["boiling_k"],
        mu=real("mu", mu),
        lorenz=real("lorenz", lorenz, "V^2/K^2"),
        theta0_k=real("theta0_k", theta0_k, "K"),
        **_spot_counts(spots),
    )
    step = reps if batch is None else integer("batch", batch, 1)
    sparks, summary = [], None
    for start in range(first, first + reps, step):
        count = min(step, first + reps - start)
        summary = model.run(
            force, current, seed=seed, first=start, count=count, n_threads=n_threads
        )
        sparks.append(summary["sparks"])
        if progress is not None:
            progress(start + count - first, reps)
    sparks_all = np.concatenate(sparks)
    eta_per = sparks_all / summary["steps"]
    ci = tuple(_core.eta_interval(sparks_all, summary["steps"], level))
    return SparkRateResult(
        eta=float(sparks_all.sum() / (summary["steps"] * reps)),
        eta_per_repetition=eta_per,
        eta_ci=ci,
        expected_eta=summary["expected_eta"],
        eta_std_single=summary["eta_std_single"],
        contact_loss_fraction=summary["contact_loss_steps"] / summary["steps"],
        steps=summary["steps"],
        sparks=sparks_all,
        seed=seed,
        first_repetition=first,
        parameters={**pair, "mu": mu, "lorenz": lorenz, "theta0_k": theta0_k, "spots": spots},
        _model=model,
        _force=force,
        _current=current,
    )


__all__ = [
    "spot_temperature",
    "contact_resistance",
    "split_current",
    "voltage_margin",
    "detachment_time",
    "VoltageMargin",
    "SpotCounts",
    "spark_rate",
    "SparkRateResult",
]
