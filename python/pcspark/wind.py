"""Turbulent cross-wind on the catenary (paper §4.1, Table 4) and its buffeting force.

The physics is in the Rust core (``pcspark_core::wind``): Kaimal along-wind and Panofsky vertical
spectra, Davenport coherence along the track, Deodatis' spectral representation, quasi-steady
drag and lift.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
import polars as pl

from . import _core
from ._arrays import finite_result, integer, limit, positive, real, series
from .errors import ParameterError, ShapeError


@dataclass(frozen=True)
class WindConditions:
    """Mean wind across the track (the paper's Table 4 conditions are ``TABLE_4``).

    Parameters
    ----------
    speed_m_s : float
        Mean wind speed at ``height_m``, m/s.
    attack_angle_deg : float, default 0
        Inclination of the mean wind above the horizontal (the paper's θ_A), degrees.
    height_m : float, default 6
        Height of the wires above ground, m.
    roughness_m : float, default 0.05
        Terrain roughness length z0, m (0.05 m: open country).
    coherence_decay : float, default 16
        Davenport's decay coefficient C of the coherence along the track, dimensionless.
    """

    speed_m_s: float
    attack_angle_deg: float = 0.0
    height_m: float = 6.0
    roughness_m: float = 0.05
    coherence_decay: float = 16.0

    def _core_args(self) -> dict:
        return dict(
            mean_speed_m_s=real("conditions.speed_m_s", self.speed_m_s, "m/s"),
            attack_angle_rad=math.radians(real("conditions.attack_angle_deg", self.attack_angle_deg, "deg")),
            height_m=real("conditions.height_m", self.height_m, "m"),
            roughness_m=real("conditions.roughness_m", self.roughness_m, "m"),
            coherence_decay=real("conditions.coherence_decay", self.coherence_decay),
        )


#: The paper's Table 4: wind speed (m/s) and attack angle (degrees).
TABLE_4 = {
    "W1": WindConditions(20.0, 20.0),
    "W2": WindConditions(20.0, 40.0),
    "W3": WindConditions(20.0, 60.0),
    "W4": WindConditions(30.0, 20.0),
    "W5": WindConditions(30.0, 40.0),
    "W6": WindConditions(30.0, 60.0),
}


@dataclass(frozen=True)
class WindField:
    """A generated turbulent wind field: the result of :func:`wind_field`.

    Attributes
    ----------
    positions_m : numpy.ndarray
        Positions along the track, m.
    t_s : numpy.ndarray
        Sample times, s.
    u_m_s, w_m_s : numpy.ndarray
        Fluctuations along the mean wind (u) and normal to it (w), shape (points, samples), m/s.
    conditions : WindConditions
        The mean wind.
    friction_velocity_m_s : float
        Friction velocity u*, m/s.
    """

    positions_m: np.ndarray
    t_s: np.ndarray
    u_m_s: np.ndarray
    w_m_s: np.ndarray
    conditions: WindConditions
    friction_velocity_m_s: float

    def to_frame(self) -> pl.DataFrame:
        """Long table: position_m, t_s, u_m_s, w_m_s."""
        p, t = np.meshgrid(self.positions_m, self.t_s, indexing="ij")
        return pl.DataFrame(
            {"position_m": p.ravel(), "t_s": t.ravel(), "u_m_s": self.u_m_s.ravel(), "w_m_s": self.w_m_s.ravel()}
        )


def wind_field(
    conditions: WindConditions,
    positions_m,
    *,
    duration_s: float,
    dt_s: float = 0.05,
    frequencies: int = 1024,
    cutoff_hz: float = 5.0,
    seed: int = 0,
) -> WindField:
    """Generate the turbulent wind at ``positions_m`` for ``duration_s``.

    The general spectral representation (Shinozuka & Deodatis: the cross-spectral matrix of
    the given points Cholesky-factored at each frequency), for any set of positions. A dynamics
    run with ``[wind]`` draws its field with the FFT form of the same method on an equally
    spaced coarse grid and interpolates it to the wire nodes (``docs/dynamics.md``); both have
    the same spectra and coherence, but a seed does not give the same series in the two.

    Parameters
    ----------
    conditions : WindConditions
        The mean wind.
    positions_m : array_like
        Positions along the track, m.
    duration_s : float
        Length of the field, s.
    dt_s : float, default 0.05
        Time step of the samples, s.
    frequencies : int, default 1024
        Spectral lines up to ``cutoff_hz``.
    cutoff_hz : float, default 5
        Highest frequency of the field, Hz.
    seed : int, default 0
        Seed of the random phases.

    Returns
    -------
    WindField
        u and w fluctuations at every position and sample, m/s.
    """
    x = series("positions_m", positions_m)
    args = _conditions(conditions)._core_args()
    duration_s = positive("duration_s", duration_s, "s")
    dt_s = positive("dt_s", dt_s, "s")
    samples = (duration_s / dt_s + 2) * max(1, x.size)
    if not samples <= limit("wind_samples"):
        raise ParameterError(
            f"duration_s = {duration_s} s with dt_s = {dt_s} s at {x.size} positions gives {samples:.3e} samples:"
            f" allowed at most {limit('wind_samples'):.0e} (size limit)"
        )
    steps = int(math.ceil(duration_s / dt_s)) + 1
    d = _core.wind_field(
        x, **args, frequencies=integer("frequencies", frequencies, 2, limit("wind_frequencies")),
        cutoff_hz=real("cutoff_hz", cutoff_hz, "Hz"), dt_s=dt_s, steps=steps, seed=integer("seed", seed),
    )
    return WindField(x, np.arange(steps) * dt_s, d["u_m_s"], d["w_m_s"], conditions, d["friction_velocity_m_s"])


def _conditions(conditions) -> WindConditions:
    if not isinstance(conditions, WindConditions):
        raise ShapeError(f"conditions must be a pcspark.wind.WindConditions, got {type(conditions).__name__}")
    return conditions


def spectra(frequency_hz, conditions: WindConditions) -> tuple[np.ndarray, np.ndarray]:
    """Kaimal along-wind and Panofsky vertical one-sided spectra of the turbulence.

    Parameters
    ----------
    frequency_hz : array_like
        Frequencies, Hz.
    conditions : WindConditions
        The mean wind.

    Returns
    -------
    tuple of numpy.ndarray
        (S_u, S_w), m²/s² per Hz.
    """
    a = _conditions(conditions)._core_args()
    f = series("frequency_hz", frequency_hz)
    s = _core.wind_spectra(f, mean_speed_m_s=a["mean_speed_m_s"], height_m=a["height_m"], roughness_m=a["roughness_m"])
    return finite_result("spectrum", s, frequency_hz=f, conditions=conditions)


def buffeting_force(
    u_m_s: float,
    w_m_s: float,
    conditions: WindConditions,
    *,
    diameter_m: float = 0.0139,
    drag_coefficient: float = 1.2,
    lift_coefficient: float = 0.0,
) -> tuple[float, float]:
    """Quasi-steady wind force per unit length on a wire.

    Parameters
    ----------
    u_m_s, w_m_s : float
        Fluctuations along and normal to the mean wind, m/s.
    conditions : WindConditions
        The mean wind.
    diameter_m : float, default 0.0139
        Wire diameter, m (a 150 mm² contact wire).
    drag_coefficient : float, default 1.2
        C_D, dimensionless (a circular cylinder at Re ≈ 1e4).
    lift_coefficient : float, default 0
        C_L, dimensionless.

    Returns
    -------
    tuple of float
        (lateral, vertical) force per unit length, N/m.
    """
    a = _conditions(conditions)._core_args()
    force = _core.buffeting_force(
        real("u_m_s", u_m_s, "m/s"), real("w_m_s", w_m_s, "m/s"), mean_speed_m_s=a["mean_speed_m_s"],
        attack_angle_rad=a["attack_angle_rad"], diameter_m=real("diameter_m", diameter_m, "m"),
        drag_coefficient=real("drag_coefficient", drag_coefficient), lift_coefficient=real("lift_coefficient", lift_coefficient),
    )
    return finite_result(
        "buffeting force", force, u_m_s=u_m_s, w_m_s=w_m_s, conditions=conditions, diameter_m=diameter_m,
        drag_coefficient=drag_coefficient, lift_coefficient=lift_coefficient,
    )


def wind_overrides(condition: str | WindConditions, *, seed: int = 0, **kw) -> dict:
    """The ``{"wind": {...}}`` overrides of :func:`pcspark.simulate` for a wind condition.

    Parameters
    ----------
    condition : str or WindConditions
        A Table 4 condition (``"W1"`` … ``"W6"``) or any :class:`WindConditions`.
    seed : int, default 0
        Seed of the turbulent field.
    **kw
        Keys added to or replacing those of the ``[wind]`` table, e.g. ``point_spacing_m=2.0``
        (m), ``turbulence="none"``, ``contact_wire={"diameter_m": 0.0139}``.

    Returns
    -------
    dict
        ``{"wind": {...}}``, to pass as ``overrides``.
    """
    if isinstance(condition, str):
        try:
            condition = TABLE_4[condition.upper()]
        except KeyError:
            raise ParameterError(
                f"wind condition '{condition}' is unknown: allowed {', '.join(TABLE_4)} (paper Table 4)"
            ) from None
    if not isinstance(condition, WindConditions):
        raise TypeError(f"condition must be a Table 4 name or WindConditions, not {type(condition).__name__}")
    table = {
        "speed_m_s": float(condition.speed_m_s),
        "attack_angle_deg": float(condition.attack_angle_deg),
        "height_m": float(condition.height_m),
        "roughness_m": float(condition.roughness_m),
        "coherence_decay": float(condition.coherence_decay),
        "seed": int(seed),
    }
    table.update(kw)
    return {"wind": table}


@dataclass
class WindResult:
    """Wind outputs of a run.

    ``contact_lateral``: time_s, pantograph, x_m, lateral_m (stagger plus blow-off of the contact
    point on the head). ``displacements``: per monitored contact-wire point (supports and
    mid-spans of the evaluation window) the mean and RMS (about the mean) of the lateral and
    vertical displacement from the calm static state, over the time the leading pantograph is in
    the evaluation window (the samples of the contact-force statistics); in a run window after
    window, over those of these steps whose recording window models the point.
    ``warnings``: the contact point leaving the head's working width (dewirement risk).
    """

    contact_lateral: pl.DataFrame
    displacements: pl.DataFrame
    warnings: list[str] = field(default_factory=list)
    info: dict = field(default_factory=dict)


def wind_result(raw: dict, t_s: np.ndarray, position_m: list, window_m: tuple[float, float]) -> WindResult:
    """Shape the core's wind outputs (see :class:`WindResult`); warns when the contact point
    leaves ±working_width/2."""
    lateral = raw["contact_lateral_m"]
    contact = pl.concat(
        [
            pl.DataFrame(
                {"time_s": t_s, "pantograph": np.full(t_s.size, p, dtype=np.int32), "x_m": position_m[p], "lateral_m": y}
            )
            for p, y in enumerate(lateral)
        ]
    )
    xs = np.asarray(raw["monitor_x_m"])
    # Monitored points alternate support, mid-span, support, ... along the window. A windowed
    # run records a point while the window recording the step models it (NaN at other steps).
    kind = ["support" if k % 2 == 0 else "mid-span" for k in range(xs.size)]
    lead = np.asarray(position_m[0])
    inside = (lead >= window_m[0]) & (lead <= window_m[1])
    ys = np.asarray(raw["monitor_lateral_m"])[:, inside]
    zs = np.asarray(raw["monitor_vertical_m"])[:, inside]
    displacements = pl.DataFrame(
        {
            "x_m": xs,
            "location": kind,
            "mean_lateral_m": np.nanmean(ys, axis=1),
            "rms_lateral_m": np.nanstd(ys, axis=1),
            "mean_vertical_m": np.nanmean(zs, axis=1),
            "rms_vertical_m": np.nanstd(zs, axis=1),
            "max_abs_lateral_m": np.nanmax(np.abs(ys), axis=1),
        }
    )
    half = 0.5 * raw["working_width_m"]
    messages = []
    for p, y in enumerate(lateral):
        worst = float(np.abs(y).max())
        if worst > half:
            k = int(np.abs(y).argmax())
            messages.append(
                f"pantograph {p}: contact point at {y[k]:+.3f} m lateral (x = {position_m[p][k]:.1f} m, "
                f"t = {t_s[k]:.2f} s) leaves the head's working width ±{half:.3f} m: dewirement risk"
            )
    for m in messages:
        warnings.warn(m, RuntimeWarning, stacklevel=3)
    info = {k: v for k, v in raw.items() if not isinstance(v, (list, np.ndarray))}
    return WindResult(contact, displacements, messages, info)


__all__ = [
    "WindConditions",
    "WindField",
    "WindResult",
    "TABLE_4",
    "wind_field",
    "wind_overrides",
    "wind_result",
    "spectra",
    "buffeting_force",
]
