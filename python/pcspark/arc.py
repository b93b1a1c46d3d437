"""Arcs as events: ignition, burning and extinction of pantograph arcs, their voltage and energy,
and the percentage of arcing NQ (EN 50317 / EN 50367).

The spark criterion of the paper (eq. 9) and the loss of contact ignite arcs; the arc model in the
Rust core (``pcspark_core::arc``) follows each one on a time step of its own, with the a-spot
population renewed over a sliding length rather than once per dynamics step, so that NQ, arcs
per km and arc energy per km do not depend on the dynamics step. docs/model.md ("Arcs") gives the
physics, the equations and the source of every default.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import polars as pl

from . import _core
from ._arrays import U64_MAX, integer, limit, positive, real, series, text
from .errors import ParameterError, ShapeError

#: The core's default arc parameters, by keyword (SI units; None: derived, see :class:`ArcModel`).
ARC_DEFAULTS: dict = dict(_core.arc_defaults())
_D = ARC_DEFAULTS
#: Shortest arc counted in NQ, s (EN 50317 practice as we understand it; the standard's text is
#: not available to us, see docs/model.md).
DEFAULT_MIN_ARC_S = 0.005
VOLTAGE_MODELS = ("static", "habedank")
#: Sliding speeds the arc model accepts, km/h (the core's 1e-3 to 1e3 m/s).
SPEED_RANGE_KMH = (3.6e-3, 3.6e3)
_OPTIONAL = ("renewal_length_m", "phase_rad", "reignition_window_s", "cassie_tau_s", "mayr_tau_s")


class ArcModel:
    """Parameters of the arc model (defaults: :data:`ARC_DEFAULTS`, the core's).

    Parameters
    ----------
    voltage_model : {"static", "habedank"}
        ``"static"``: Ayrton's characteristic u = α + β·l + (γ + δ·l)/|i| at every instant;
        ``"habedank"``: a Cassie and a Mayr conductance in series whose steady state is that
        characteristic; needs ``cassie_tau_s`` and ``mayr_tau_s`` (s).
    contact_width_m : float
        Contact width l0 of strip on wire, m (paper §2.2: 0.025): the default renewal length and,
        over the speed, the default re-ignition window.
    renewal_length_m : float or None
        Sliding length over which the a-spot population renews, m (None: ``contact_width_m``).
    step_s : float
        Time step of the arc model, s (default 2e-5).
    frequency_hz : float
        Supply frequency, Hz (50; 0 for DC).
    phase_rad : float or None
        Phase of the current at t = 0, rad (None: drawn per repetition).
    power_factor_angle_rad : float
        Angle by which the supply voltage leads the current, rad (0: unity power factor).
    supply_amplitude_v : float
        U_m of eq. 10, V (27.5e3, the paper's choice).
    reignition_window_s : float or None
        Window after a current zero within which the supply can re-ignite the arc, s (None:
        contact width / speed, the paper's Δt of eq. 10).
    breakdown_v, breakdown_field_v_m : float
        Breakdown voltage U_b + E_b·l of a gap of length l (V, V/m).
    micro_gap_m : float
        Length of a contact arc's micro-gap, m.
    min_current_a : float
        Minimum arc current, A.
    falls_v : float
        α of the static characteristic: the electrode falls, V.
    gradient_v_m : float
        β: the column gradient, V/m.
    power_w : float
        γ: the power term, W.
    power_w_m : float
        δ: the power term per unit arc length, W/m.
    cassie_tau_s, mayr_tau_s : float or None
        Time constants τ_c and τ_m of the Habedank model, s.
    """

    def __init__(
        self,
        *,
        voltage_model: str = "static",
        contact_width_m: float = _D["contact_width_m"],
        renewal_length_m: float | None = _D["renewal_length_m"],
        step_s: float = _D["step_s"],
        frequency_hz: float = _D["frequency_hz"],
        phase_rad: float | None = _D["phase_rad"],
        power_factor_angle_rad: float = _D["power_factor_angle_rad"],
        supply_amplitude_v: float = _D["supply_amplitude_v"],
        reignition_window_s: float | None = _D["reignition_window_s"],
        breakdown_v: float = _D["breakdown_v"],
        breakdown_field_v_m: float = _D["breakdown_field_v_m"],
        micro_gap_m: float = _D["micro_gap_m"],
        min_current_a: float = _D["min_current_a"],
        falls_v: float = _D["falls_v"],
        gradient_v_m: float = _D["gradient_v_m"],
        power_w: float = _D["power_w"],
        power_w_m: float = _D["power_w_m"],
        cassie_tau_s: float | None = None,
        mayr_tau_s: float | None = None,
    ):
        model = text("voltage_model", voltage_model)
        if model not in VOLTAGE_MODELS:
            raise ParameterError(f"voltage_model = {voltage_model!r} is not one of {', '.join(VOLTAGE_MODELS)}")
        given = dict(locals())
        merged = {k: given[k] for k in ARC_DEFAULTS}
        if model == "habedank" and (cassie_tau_s is None or mayr_tau_s is None):
            raise ParameterError("voltage_model = 'habedank' needs cassie_tau_s and mayr_tau_s (s)")
        if model == "static":
            merged["cassie_tau_s"] = merged["mayr_tau_s"] = None
        self.voltage_model = model
        self.parameters = {k: (None if v is None and k in _OPTIONAL else real(k, v)) for k, v in merged.items()}
        self._core = _core.ArcModel(**self.parameters)

    def __repr__(self) -> str:
        changed = {k: v for k, v in self.parameters.items() if v != ARC_DEFAULTS[k]}
        inner = ", ".join(f"{k}={v!r}" for k, v in changed.items())
        return f"ArcModel(voltage_model={self.voltage_model!r}{', ' if inner else ''}{inner})"


@dataclass(frozen=True)
class ArcResult:
    """The arcs of every repetition of one run.

    ``events`` has one row per arc: repetition, start_s, x_m, duration_ms, energy_j,
    peak_voltage_v, kind (``contact`` | ``separation``), reignitions. ``summary`` holds the means
    over the repetitions: arcs, counted_arcs (those of at least ``min_arc_s``), nq_pct,
    arcs_per_km, arc_energy_j_per_km, mean_arc_ms, max_arc_ms, arc_peak_voltage_v.
    """

    events: pl.DataFrame
    summary: dict
    min_arc_s: float
    duration_s: float
    distance_m: float
    repetitions: int
    model: ArcModel = field(repr=False)

    @property
    def nq_pct(self) -> float:
        """Percentage of arcing NQ: counted arcing time over the run's time, %."""
        return float(self.summary["nq_pct"])


def run_arcs(
    spark_model,
    force_n,
    current_a,
    *,
    dt_s: float,
    speed_kmh: float,
    gap_m=None,
    position_m=None,
    start_s: float = 0.0,
    model: ArcModel | None = None,
    repetitions: int = 1,
    seed: int = 0,
    first_repetition: int = 0,
    min_arc_s: float = DEFAULT_MIN_ARC_S,
    n_threads: int | None = None,
) -> ArcResult:
    """Run the arc model of a spark model (``_core.SparkModel``) over a series; see
    :meth:`pcspark.SparkRateResult.arcs` for the parameters."""
    model = ArcModel() if model is None else model
    if not isinstance(model, ArcModel):
        raise ShapeError(f"model must be a pcspark.ArcModel, got {type(model).__name__}")
    reps = integer("repetitions", repetitions, 1, limit("repetitions"))
    first = integer("first_repetition", first_repetition, 0, U64_MAX - reps)
    if n_threads is not None:
        n_threads = integer("n_threads", n_threads, 1, limit("threads"))
    speed = positive("speed_kmh", speed_kmh, "km/h")
    if not SPEED_RANGE_KMH[0] <= speed <= SPEED_RANGE_KMH[1]:
        raise ParameterError(f"speed_kmh = {speed} km/h is out of range: allowed [{SPEED_RANGE_KMH[0]:g}, {SPEED_RANGE_KMH[1]:g}] km/h")
    raw = model._core.run(
        spark_model,
        series("force_n", force_n),
        series("current_a", current_a),
        None if gap_m is None else series("gap_m", gap_m),
        None if position_m is None else series("position_m", position_m),
        start_s=real("start_s", start_s, "s"),
        dt_s=real("dt_s", dt_s, "s"),
        speed_m_s=speed / 3.6,
        seed=integer("seed", seed),
        first=first,
        count=reps,
        min_arc_s=real("min_arc_s", min_arc_s, "s"),
        n_threads=n_threads,
    )
    events = pl.DataFrame(
        {
            "repetition": raw["repetition"],
            "start_s": raw["start_s"],
            "x_m": raw["x_m"],
            "duration_ms": 1e3 * raw["duration_s"],
            "energy_j": raw["energy_j"],
            "peak_voltage_v": raw["peak_voltage_v"],
            "kind": pl.Series(raw["kind"], dtype=pl.String),
            "reignitions": raw["reignitions"],
        }
    )
    return ArcResult(
        events=events,
        summary=dict(raw["summary"]),
        min_arc_s=float(min_arc_s),
        duration_s=float(raw["duration_total_s"]),
        distance_m=float(raw["distance_m"]),
        repetitions=reps,
        model=model,
    )


def combine_arcs(results) -> ArcResult:
    """Several arc runs over the same series and repetitions taken together (the contact points
    of one pantograph): their events in order of repetition and start, their arcs and burning
    times added up; NQ is the counted burning time of all of them over the run's time (arcs on
    two points at once both count). One run combines to its own summary.

    Parameters
    ----------
    results : sequence of ArcResult
        Runs of equal duration, distance and repetitions.

    Returns
    -------
    ArcResult
    """
    results = list(results)
    if not results or not all(isinstance(r, ArcResult) for r in results):
        raise ShapeError("results must be a non-empty sequence of pcspark.ArcResult")
    first = results[0]
    for k, r in enumerate(results[1:], 1):
        if (r.repetitions, r.duration_s, r.distance_m, r.min_arc_s) != (first.repetitions, first.duration_s, first.distance_m, first.min_arc_s):
            raise ShapeError(f"results[{k}] is not a run over the same series and repetitions as results[0]")
    if len(results) == 1:
        return first
    e = pl.concat([r.events for r in results]).sort("repetition", "start_s", maintain_order=True)
    reps, km = first.repetitions, first.distance_m / 1e3
    duration_ms = e["duration_ms"]
    counted = duration_ms.filter(duration_ms >= 1e3 * first.min_arc_s)
    summary = {
        "arcs": e.height / reps,
        "counted_arcs": counted.len() / reps,
        "nq_pct": 100.0 * (counted.sum() * 1e-3 + 0.0) / (first.duration_s * reps),
        "arcs_per_km": e.height / (reps * km),
        "arc_energy_j_per_km": (e["energy_j"].sum() + 0.0) / (reps * km),
        "mean_arc_ms": float(duration_ms.sum() / e.height) if e.height else 0.0,
        "max_arc_ms": float(duration_ms.max()) if e.height else 0.0,
        "arc_peak_voltage_v": float(e["peak_voltage_v"].max()) if e.height else 0.0,
    }
    return ArcResult(e, summary, first.min_arc_s, first.duration_s, first.distance_m, reps, first.model)


__all__ = ["ARC_DEFAULTS", "DEFAULT_MIN_ARC_S", "ArcModel", "ArcResult", "combine_arcs", "run_arcs"]
