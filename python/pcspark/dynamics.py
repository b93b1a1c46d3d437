"""Pantograph–catenary dynamics (paper section 3.1, eq. 11–12, Table 1): one run of a catenary
described in TOML, its EN 50318 statistics, and the static analysis (dropper lengths, profile,
elasticity).

The physics runs in the Rust core (``pcspark._core``); this module reads configurations, shapes
the results as polars DataFrames and holds the EN 50318:2002 acceptance ranges.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Callable, Mapping, Sequence

import numpy as np
import polars as pl

from . import _core
from ._arrays import finite_series, real, series, text as _text
from .errors import ConfigError, ParameterError, PcsparkError, ShapeError
from .survey import apply_survey
from .wind import WindResult, wind_result

try:
    import tomllib
except ImportError:  # Python 3.10
    import tomli as tomllib  # type: ignore[no-redef]

#: EN 50318:2002 reference results (contact force filtered 0–20 Hz). Source: Wang et al. (2016),
#: Table III, identical to the seed paper's Table 1 (reference notes §1.1, confirmed).
EN50318_2002_RANGES: dict[float, dict[str, tuple[float, float]]] = {
    250.0: {
        "mean_n": (110.0, 120.0),
        "std_n": (26.0, 31.0),
        "stat_max_n": (190.0, 210.0),
        "stat_min_n": (20.0, 40.0),
        "max_n": (175.0, 210.0),
        "min_n": (50.0, 75.0),
        "uplift_support_max_mm": (48.0, 55.0),
        "contact_loss_pct": (0.0, 0.0),
    },
    300.0: {
        "mean_n": (110.0, 120.0),
        "std_n": (32.0, 40.0),
        "stat_max_n": (210.0, 230.0),
        "stat_min_n": (-5.0, 20.0),
        "max_n": (190.0, 225.0),
        "min_n": (30.0, 55.0),
        "uplift_support_max_mm": (55.0, 65.0),
        "contact_loss_pct": (0.0, 0.0),
    },
}

STAT_KEYS = (
    "mean_n",
    "std_n",
    "std_0_5hz_n",
    "std_5_20hz_n",
    "stat_max_n",
    "stat_min_n",
    "max_n",
    "min_n",
    "uplift_support_max_mm",
    "contact_loss_pct",
)


def example_config(name: str) -> str:
    """TOML text of a shipped catenary: ``en50318_2002``, ``en50318_2018`` or ``beijing_shanghai_350``."""
    if _text("name", name) not in example_names():
        raise ConfigError(f"unknown example '{name}'; known: {', '.join(example_names())}")
    try:
        return resources.files("pcspark").joinpath("data", f"{name}.toml").read_text()
    except FileNotFoundError as exc:
        raise ConfigError(f"unknown example '{name}'; known: {', '.join(example_names())}") from exc


def example_names() -> list[str]:
    """Names of the shipped catenaries."""
    return sorted(p.name[:-5] for p in resources.files("pcspark").joinpath("data").iterdir() if p.name.endswith(".toml"))


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float, np.integer, np.floating)):
        return repr(float(v)) if isinstance(v, (float, np.floating)) else str(int(v))
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, Mapping):
        return "{" + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + "}"
    raise ConfigError(f"cannot write {type(v).__name__} to TOML")


def to_toml(data: Mapping, _prefix: str = "") -> str:
    """Write a nested mapping (tables of scalars and arrays) as TOML."""
    if not isinstance(data, Mapping):
        raise ShapeError(f"to_toml needs a mapping of TOML tables, got {type(data).__name__}")
    lines = [f"{k} = {_toml_value(v)}" for k, v in data.items() if not isinstance(v, Mapping)]
    for k, v in data.items():
        if isinstance(v, Mapping):
            name = f"{_prefix}{k}"
            lines.append(f"\n[{name}]")
            lines.append(to_toml(v, name + "."))
    return "\n".join(lines)


def _merged(base: dict, patch: Mapping) -> dict:
    """``patch`` merged onto ``base`` table by table, without changing ``base`` (the tables on
    the patched paths are new, the others shared)."""
    out = dict(base)
    for k, v in patch.items():
        out[k] = _merged(out[k], v) if isinstance(v, Mapping) and isinstance(out.get(k), dict) else v
    return out


#: Deepest nesting of tables and arrays in overrides.
MAX_OVERRIDE_DEPTH = 16


def _check_depth(value, path: str, depth: int = 0) -> None:
    """Overrides nested at most :data:`MAX_OVERRIDE_DEPTH` tables or arrays deep."""
    if depth > MAX_OVERRIDE_DEPTH:
        raise ConfigError(f"{path}: nested more than {MAX_OVERRIDE_DEPTH} tables or arrays deep")
    if isinstance(value, Mapping):
        for k, v in value.items():
            _check_depth(v, f"{path}.{k}", depth + 1)
    elif isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            _check_depth(v, f"{path}[{i}]", depth + 1)


def config_text(config, overrides: Mapping | None = None) -> str:
    """TOML text of a catenary configuration, with optional overrides.

    Parameters
    ----------
    config : str, pathlib.Path or mapping
        A path, TOML text, a shipped example name (:func:`example_names`) or a mapping of
        TOML tables.
    overrides : mapping, optional
        Nested tables merged onto the configuration, e.g. ``{"simulation": {"dt_s": 5e-4}}``
        (a ``survey`` table among them included).

    Returns
    -------
    str
        The TOML text; a ``[survey]`` table is replaced by the height and stagger tables its
        file holds (:func:`pcspark.survey.apply_survey`; a relative path is resolved against
        the configuration file's folder, the shipped examples' folder, or the working folder
        for text and mappings).
    """
    return _with_overrides(_prepared(config), overrides)


def _prepared(config) -> tuple[str | dict, Path]:
    """A configuration read once: its text (without a survey) or its tables with the survey
    applied, and the folder relative file names are read from."""
    base = Path.cwd()
    if isinstance(config, Mapping):
        _check_depth(config, "config")
        data = dict(config)
    elif not isinstance(config, (str, Path)):
        raise ShapeError(
            f"config must be a path, TOML text, a shipped example name or a mapping, got {type(config).__name__}"
        )
    else:
        text = str(config)
        if "\n" not in text and text in example_names():
            text = example_config(text)
            base = Path(str(resources.files("pcspark").joinpath("data")))
        elif isinstance(config, Path) or ("\n" not in text and "=" not in text):
            base = Path(text).parent
            text = read_config_file(text)
        if "survey" not in text:
            return text, base
        data = _parse(text)
        if "survey" not in data:
            return text, base
    return (apply_survey(data, base) if "survey" in data else data), base


def _parse(text: str) -> dict:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"invalid TOML: {exc}") from exc


def _with_overrides(prepared: tuple[str | dict, Path], overrides: Mapping | None) -> str:
    """The TOML text of a prepared configuration with ``overrides`` merged onto it (a survey
    they name applied)."""
    if overrides is not None and not isinstance(overrides, Mapping):
        raise ShapeError(f"overrides must be a mapping of TOML tables, got {type(overrides).__name__}")
    config, base = prepared
    if overrides is None and isinstance(config, str):
        return config
    _check_depth(overrides or {}, "overrides")
    data = _merged(_parse(config) if isinstance(config, str) else config, overrides or {})
    return to_toml(apply_survey(data, base) if "survey" in data else data)


def read_config_file(path) -> str:
    """The text of a configuration file; a missing, unreadable or non-UTF-8 file is a
    ``ConfigError`` naming it."""
    try:
        return Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else exc
        raise ConfigError(f"configuration file '{path}' cannot be read: {reason}") from None


#: The gap given to a contact wire out of the head's reach (no arc can burn or restrike there), m.
OUT_OF_REACH_GAP_M = 1.0


@dataclass
class DynamicsResult:
    """One dynamics run: the result of :func:`simulate`.

    Attributes
    ----------
    contact : polars.DataFrame
        Per step, pantograph and contact wire within the head's reach (the wire in running,
        and in an overlap every other wire over the head within ± half its working width):
        ``time_s``, ``pantograph``, ``wire`` (0-based: the tension section), ``x_m`` (contact
        position along the line), ``force_n`` (that wire's contact force, unfiltered; 0 while
        it does not touch the head), ``head_displacement_m``, ``gap_m`` (head to that wire),
        ``in_window`` (the contact point lies in the evaluation window ``info["window_m"]``;
        the spans before and after it are run-in and run-out). A line of one section has one
        row per pantograph and step, ``wire`` 0.
    contact_total : polars.DataFrame
        Per step and pantograph, summed over the wires: ``time_s``, ``pantograph``, ``x_m``,
        ``force_n`` (sum of the wires' forces), ``head_displacement_m``, ``gap_m`` (the
        smallest gap of the wires in reach), ``in_window``. The EN 50318 ``stats`` are of this
        force in the window: filter ``pl.col("in_window")`` before computing a spark rate.
    supports : polars.DataFrame
        ``time_s``, ``support_x_m``, ``uplift_m`` of the contact wire at each support.
    droppers : polars.DataFrame
        Per dropper: lengths, static, minimum and maximum force (N), ``slackened``.
    steps : polars.DataFrame
        ``time_s``, ``slack_droppers``, ``iterations`` per step.
    stats : list of dict
        EN 50318 statistics per pantograph over the evaluation window (force filtered 0–20 Hz):
        ``mean_n``, ``std_n``, ``std_0_5hz_n``, ``std_5_20hz_n``, ``stat_max_n``, ``stat_min_n``,
        ``max_n``, ``min_n`` (N), ``uplift_support_max_mm`` (mm), ``contact_loss_pct`` (%).
    info : dict
        Run information: ``dt_s``, the evaluation window ``window_m``, ``wall_s``,
        ``converged_steps``, ``iterated_bar_steps``, ...
    wind : WindResult or None
        Wind outputs; None in calm air.
    """

    contact: pl.DataFrame
    contact_total: pl.DataFrame
    supports: pl.DataFrame
    droppers: pl.DataFrame
    steps: pl.DataFrame
    stats: list[dict[str, float]]
    info: dict = field(default_factory=dict)
    #: Wind outputs: blow-off of the contact wire, lateral contact position, warnings;
    #: ``None`` in calm air.
    wind: WindResult | None = None

    def wire_forces(self, pantograph: int = 0) -> np.ndarray:
        """Contact force of every wire on ``pantograph`` at every step, N: shape (wires, steps),
        0 where a wire is out of reach or contact (series for :func:`pcspark.spark_rate` per
        contact point; see :func:`pcspark.spark.split_current` for the current)."""
        return self._per_wire(pantograph, "force_n", 0.0)

    def wire_gaps(self, pantograph: int = 0) -> np.ndarray:
        """Head-to-wire gap of every wire on ``pantograph`` at every step, m: shape (wires,
        steps), :data:`OUT_OF_REACH_GAP_M` where a wire is out of reach."""
        return self._per_wire(pantograph, "gap_m", OUT_OF_REACH_GAP_M)

    def _per_wire(self, pantograph: int, column: str, fill: float) -> np.ndarray:
        """A column of :attr:`contact` per wire and step of one pantograph, ``fill`` out of reach."""
        steps = self.contact_total.filter(pl.col("pantograph") == pantograph).height
        c = self.contact.filter(pl.col("pantograph") == pantograph)
        out = np.full((int(self.contact["wire"].max()) + 1, steps), fill)
        index = np.searchsorted(self.steps["time_s"].to_numpy(), c["time_s"].to_numpy())
        out[c["wire"].to_numpy(), index] = c[column].to_numpy()
        return out

    def pantograph_label(self, p: int) -> str:
        """``leading``/``trailing`` for two pantographs, ``single`` for one, else the index."""
        n = len(self.stats)
        if n == 1:
            return "single"
        return {0: "leading", n - 1: "trailing"}.get(p, str(p))


def _wire_rows(raw: dict, p: int) -> pl.DataFrame:
    """The contact rows of pantograph ``p``: one per step and wire in reach, by step then wire."""
    t = raw["time_s"]
    gap = np.stack(raw["wire_gap_m"][p])
    force = np.stack(raw["wire_force_n"][p])
    wire, step = np.nonzero(np.isfinite(gap))
    order = np.lexsort((wire, step))
    wire, step = wire[order], step[order]
    return pl.DataFrame(
        {
            "time_s": t[step],
            "pantograph": np.full(step.size, p, dtype=np.int32),
            "wire": wire.astype(np.int32),
            "x_m": raw["position_m"][p][step],
            "force_n": force[wire, step],
            "head_displacement_m": raw["head_displacement_m"][p][step],
            "gap_m": gap[wire, step],
        }
    ).with_columns(_in_window(raw["info"]["window_m"]))


def _in_window(window_m) -> pl.Expr:
    """``in_window``: the contact point lies in the evaluation window [start, end] along track
    (the samples of the EN 50318 statistics)."""
    lo, hi = window_m
    return pl.col("x_m").is_between(lo, hi, closed="both").alias("in_window")


def _result(raw: dict, wall_s: float | None) -> DynamicsResult:
    t = raw["time_s"]
    n_p = len(raw["contact_force_n"])
    contact = pl.concat([_wire_rows(raw, p) for p in range(n_p)])
    contact_total = pl.concat(
        [
            pl.DataFrame(
                {
                    "time_s": t,
                    "pantograph": np.full(t.size, p, dtype=np.int32),
                    "x_m": raw["position_m"][p],
                    "force_n": raw["contact_force_n"][p],
                    "head_displacement_m": raw["head_displacement_m"][p],
                    "gap_m": raw["gap_m"][p],
                }
            ).with_columns(_in_window(raw["info"]["window_m"]))
            for p in range(n_p)
        ]
    )
    xs = raw["support_x_m"]
    supports = pl.concat(
        [
            pl.DataFrame({"time_s": t, "support_x_m": np.full(t.size, x), "uplift_m": raw["support_uplift_m"][k]})
            for k, x in enumerate(xs)
        ]
    ) if len(xs) else pl.DataFrame({"time_s": [], "support_x_m": [], "uplift_m": []})
    droppers = pl.DataFrame(raw["droppers"]).with_columns(slackened=pl.col("min_force_n") <= 0.0)
    steps = pl.DataFrame({"time_s": t, "slack_droppers": raw["slack_droppers"], "iterations": raw["iterations"]})
    info = dict(raw["info"])
    # Steps of the one-pass stepping iterated to convergence (many cable bars beyond its stability
    # bound), and steps that iterated their few bars beyond it.
    info["converged_steps"] = int(raw["converged_steps"])
    info["iterated_bar_steps"] = int(raw["iterated_bar_steps"])
    if wall_s is not None:
        info["wall_s"] = wall_s
    wind = wind_result(raw["wind"], t, raw["position_m"], raw["info"]["window_m"]) if "wind" in raw else None
    return DynamicsResult(contact, contact_total, supports, droppers, steps, [dict(s) for s in raw["stats"]], info, wind)


def simulate(
    config,
    speed_kmh: float,
    *,
    overrides: Mapping | None = None,
    progress: Callable[[float, float], None] | None = None,
) -> DynamicsResult:
    """Run the pantograph(s) of ``config`` along its catenary (paper §3.1, eq. 11–12).

    Parameters
    ----------
    config : str, pathlib.Path or mapping
        The catenary: a path, TOML text, a shipped example name (:func:`example_names`) or a
        mapping of TOML tables.
    speed_kmh : float
        Train speed, km/h.
    overrides : mapping, optional
        Nested tables merged onto ``config``, e.g. ``{"simulation": {"vertical_plane": True}}``.
    progress : callable, optional
        ``progress(simulated_s, total_s)`` (s), called a few times per simulated second.

    Returns
    -------
    DynamicsResult
        Contact force, uplift, droppers and the EN 50318 statistics.

    Raises
    ------
    ConfigError
        Invalid configuration, naming the key path.
    SimulationError
        A run that diverges, saying when and why.
    """
    import time

    text = config_text(config, overrides)
    if progress is not None and not callable(progress):
        raise ShapeError(f"progress must be callable or None, got {type(progress).__name__}")
    t0 = time.perf_counter()
    raw = _core.dynamics_simulate(text, real("speed_kmh", speed_kmh, "km/h"), progress)
    return _result(raw, time.perf_counter() - t0)


def simulate_many(
    config,
    speed_kmh: float,
    overrides: Sequence[Mapping],
    *,
    progress: Callable[[float, float], None] | None = None,
) -> list[DynamicsResult]:
    """Runs of ``config`` at ``speed_kmh``, one per entry of ``overrides``, batched: the runs that
    share the effective stiffness K_eff (same catenary, pantograph, contact and numerics; they
    differ in their loads: irregularity, uplift, the wind's turbulence and seed) share its one
    factorisation and are stepped together, their solves side by side (docs/dynamics.md,
    "Batched runs"). Runs that do not share it are grouped apart by themselves.

    Parameters
    ----------
    config : str, pathlib.Path or mapping
        The catenary, as for :func:`simulate`.
    speed_kmh : float
        Train speed, km/h.
    overrides : sequence of mappings
        One entry per run: nested tables merged onto ``config`` as :func:`simulate`'s
        ``overrides``, e.g. ``[{"irregularity": {"amplitude_m": 0.002}}, ...]``.
    progress : callable, optional
        ``progress(simulated_s, total_s)`` (s, summed over the runs), called a few times per
        simulated second.

    Returns
    -------
    list of DynamicsResult
        One result per entry, in order, each equal to :func:`simulate` of the same inputs (to
        the bit); ``info["wall_s"]`` is the wall time of the whole call. An entry that runs
        window after window (``[simulation.travelling_window]``, of the file or of the entry)
        runs as :func:`simulate` runs it, after the batch (``progress`` reports it on its own).

    Raises
    ------
    ShapeError
        ``overrides`` not a sequence of mappings (naming the entry).
    ConfigError, ParameterError
        An invalid entry, named ``overrides[k]`` with its key.
    SimulationError
        A run that diverges, named ``overrides[k]``.
    """
    import time

    if isinstance(overrides, (str, bytes, Mapping)) or not isinstance(overrides, Sequence):
        raise ShapeError(f"overrides must be a sequence of mappings of TOML tables, got {type(overrides).__name__}")
    prepared = _prepared(config)
    texts = []
    for k, entry in enumerate(overrides):
        if not isinstance(entry, Mapping):
            raise ShapeError(f"overrides[{k}] must be a mapping of TOML tables, got {type(entry).__name__}")
        try:
            texts.append(_with_overrides(prepared, entry))
        except (ConfigError, ShapeError) as exc:
            raise type(exc)(f"overrides[{k}]: {exc}") from None
    if progress is not None and not callable(progress):
        raise ShapeError(f"progress must be callable or None, got {type(progress).__name__}")
    speed = real("speed_kmh", speed_kmh, "km/h")
    windowed = [k for k, text in enumerate(texts) if _travelling_window(text)]
    for k in windowed:
        _named(k, lambda: _core.dynamics_check_config(texts[k]))
    batched = [k for k in range(len(texts)) if k not in set(windowed)]
    t0 = time.perf_counter()
    raws = dict(zip(batched, _core.dynamics_simulate_many([texts[k] for k in batched], speed, progress) if batched else []))
    for k in windowed:
        raws[k] = _named(k, lambda: _core.dynamics_simulate(texts[k], speed, progress))
    wall_s = time.perf_counter() - t0
    return [_result(raws[k], wall_s) for k in range(len(texts))]


def _travelling_window(text: str) -> bool:
    """The configuration runs window after window (``[simulation.travelling_window]``)."""
    if "travelling_window" not in text:
        return False
    simulation = _parse(text).get("simulation", {})
    return isinstance(simulation, dict) and "travelling_window" in simulation


def _named(k: int, call):
    """``call()``, its pcspark error named ``overrides[k]``."""
    try:
        return call()
    except PcsparkError as exc:
        raise type(exc)(f"overrides[{k}]: {exc}") from None


@dataclass
class StaticResult:
    """Shape-found catenary: the result of :func:`static_analysis`.

    Attributes
    ----------
    profile : polars.DataFrame
        ``x_m``, ``contact_y_m``, ``contact_z_m``, ``messenger_z_m``: the static wire positions, m.
    droppers : polars.DataFrame
        Dropper lengths (m) and static forces (N).
    elasticity : polars.DataFrame
        ``x_m``, ``elasticity_mm_n``: uplift per unit upward force at the contact point, mm/N.
    support_force_n : numpy.ndarray
        Vertical support forces, N.
    info : dict
        Shape-finding information.
    """

    profile: pl.DataFrame
    droppers: pl.DataFrame
    elasticity: pl.DataFrame
    support_force_n: np.ndarray
    info: dict


@dataclass
class LineGeometry:
    """Supports and droppers along a line, as the model builds it.

    Attributes
    ----------
    supports : polars.DataFrame
        One row per support (the two anchored ends included): ``x_m``, ``height_m`` (designed
        contact-wire height), ``stagger_m``, ``encumbrance_m``.
    droppers : polars.DataFrame
        One row per dropper: ``span`` (0-based) and ``x_m``.
    window_m : tuple of float
        The evaluation window along track, m.
    """

    supports: pl.DataFrame
    droppers: pl.DataFrame
    window_m: tuple[float, float]

    def span_of(self, x_m) -> np.ndarray:
        """Span index (0-based) of each position (clipped to the line's spans)."""
        x = self.supports["x_m"].to_numpy()
        return np.clip(np.searchsorted(x, np.asarray(x_m, dtype=float), side="right") - 1, 0, x.size - 2)

    def span_fraction(self, x_m) -> np.ndarray:
        """Position of each ``x_m`` within its span, 0 at its first support, 1 at its last."""
        x = self.supports["x_m"].to_numpy()
        s = self.span_of(x_m)
        return (np.asarray(x_m, dtype=float) - x[s]) / (x[s + 1] - x[s])


def line_geometry(config, overrides: Mapping | None = None) -> LineGeometry:
    """The supports and droppers of a catenary or line file (spans of their own or equal spans).

    Parameters
    ----------
    config : str or path-like
        Catenary TOML text, a path to one, or a shipped example name.
    overrides : mapping, optional
        Nested tables merged onto ``config``.

    Returns
    -------
    LineGeometry
    """
    raw = _core.dynamics_line_geometry(config_text(config, overrides))
    supports = pl.DataFrame({k.removeprefix("support_"): raw[k] for k in ("support_x_m", "support_height_m", "support_stagger_m", "support_encumbrance_m")})
    droppers = pl.DataFrame({"span": raw["dropper_span"], "x_m": raw["dropper_x_m"]})
    return LineGeometry(supports, droppers, tuple(raw["window_m"]))


def static_analysis(config, *, positions_m=None, force_n: float = 100.0, overrides: Mapping | None = None) -> StaticResult:
    """Static equilibrium (dropper lengths, wire profile) and elasticity of a catenary.

    Parameters
    ----------
    config : str, pathlib.Path or mapping
        The catenary, as for :func:`simulate`.
    positions_m : array_like, optional
        Positions along the line where the elasticity is computed, m (default: the first span
        of the evaluation window, every 1 m).
    force_n : float, default 100
        Upward test force at the contact point, N (full nonlinear static solve).
    overrides : mapping, optional
        Nested tables merged onto ``config``.

    Returns
    -------
    StaticResult
        Profile, droppers and elasticity.
    """
    text = config_text(config, overrides)
    if positions_m is None:
        supports = line_geometry(text).supports["x_m"].to_numpy()
        first = int(tomllib.loads(text)["simulation"]["evaluation_first_span"])
        a, b = supports[first], supports[first + 1]
        positions_m = a + np.arange(0.0, (b - a) + 1e-9, 1.0)
    xs = series("positions_m", positions_m)
    raw = _core.dynamics_static(text, xs, real("force_n", force_n, "N"))
    profile = pl.DataFrame(
        {k: raw[k] for k in ("x_m", "contact_y_m", "contact_z_m", "messenger_z_m")}
    )
    elasticity = pl.DataFrame({"x_m": xs, "elasticity_mm_n": raw["elasticity_m_n"] * 1e3})
    return StaticResult(profile, pl.DataFrame(raw["droppers"]), elasticity, raw["support_force_n"], dict(raw["info"]))


#: Largest magnitude :func:`low_pass` filters (its transients overshoot the input).
LOW_PASS_MAX = 1e300


def low_pass(x, cutoff_hz: float, sample_hz: float) -> np.ndarray:
    """The EN 50318 zero-phase 4th-order Butterworth low-pass used for the statistics.

    Parameters
    ----------
    x : array_like
        Series sampled at ``sample_hz``.
    cutoff_hz : float
        Cut-off frequency, Hz (20 Hz for EN 50318), below the Nyquist frequency.
    sample_hz : float
        Sampling frequency, Hz.

    Returns
    -------
    numpy.ndarray
        The filtered series, in the unit of ``x``.
    """
    x = finite_series("x", x)
    if x.size and np.abs(x).max() > LOW_PASS_MAX:
        k = int(np.argmax(np.abs(x)))
        raise ParameterError(f"x[{k}] = {x[k]:.6g} is out of range: allowed |x| <= {LOW_PASS_MAX:g} (the filter's overshoot must stay finite)")
    return _core.dynamics_low_pass(x, real("cutoff_hz", cutoff_hz, "Hz"), real("sample_hz", sample_hz, "Hz"))


def check_ranges(stats: Mapping[str, float], ranges: Mapping[str, tuple[float, float]]) -> dict[str, bool]:
    """Pass/fail of every statistic against its (inclusive) range.

    Values are rounded to the precision the standard quotes (0.1 N, 0.1 mm, 0.01 %) before
    comparing.

    Parameters
    ----------
    stats : mapping
        Statistics of a run (``DynamicsResult.stats[p]``), in their units (N, mm, %).
    ranges : mapping
        ``{name: (low, high)}``, e.g. ``EN50318_2002_RANGES[300.0]``.

    Returns
    -------
    dict
        ``{name: passed}`` for every name of ``ranges``.
    """
    out = {}
    for key, (lo, hi) in ranges.items():
        if key not in stats:
            raise ParameterError(f"stats has no '{key}' (ranges name it); stats keys: {', '.join(map(str, stats))}")
        v = real(f"stats['{key}']", stats[key])
        out[key] = bool(math.isfinite(v) and lo <= round(v, 1 if key != "contact_loss_pct" else 2) <= hi)
    return out


__all__ = [
    "EN50318_2002_RANGES",
    "STAT_KEYS",
    "DynamicsResult",
    "LineGeometry",
    "StaticResult",
    "check_ranges",
    "config_text",
    "example_config",
    "example_names",
    "line_geometry",
    "low_pass",
    "simulate",
    "simulate_many",
    "static_analysis",
    "to_toml",
]
