"""matplotlib figures: the paper's Figure 8 (ΔU_m over a cycle), a spark-rate run and the
paper's Figure 17 (pantograph current through the operating states)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg", force=False)
import math  # noqa: E402
from collections.abc import Mapping  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ._arrays import finite_series, integer, positive, real, text  # noqa: E402
from .errors import ParameterError, ShapeError  # noqa: E402


def _instance(name: str, value, kind: type):
    """``value`` must be a ``kind`` (the result object a figure is drawn from)."""
    if not isinstance(value, kind):
        raise ShapeError(f"{name} must be a {kind.__name__}, got {type(value).__name__}")
    return value


def _column(name: str, value, table) -> str:
    """``value``: the name of a column of ``table``."""
    if text(name, value) not in table.columns:
        raise ParameterError(f"{name} = {value!r} is not a column of the table: allowed {table.columns}")
    return value


def voltage_margin_figure(margin):
    """ΔU_m(t0) over one cycle with its minimum and the breakdown voltage (paper Figure 8).

    Parameters
    ----------
    margin : VoltageMargin
        The result of ``pcspark.voltage_margin``.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(margin.t0_s * 1e3, margin.voltage_v, lw=1.2, label="ΔU_m(t0), eq. 10")
    ax.axhline(margin.breakdown_v, color="tab:red", ls="--", lw=1, label=f"breakdown {margin.breakdown_v:g} V")
    ax.plot([margin.min_t0_s * 1e3], [margin.min_voltage_v], "ko", label=f"minimum {margin.min_voltage_v:.2f} V")
    ax.set_yscale("log")
    ax.set_xlabel("t0 (ms)")
    ax.set_ylabel("ΔU_m (V)")
    ax.set_title(f"Supply-voltage criterion, Δt = {margin.detachment_s * 1e3:.3f} ms")
    ax.legend(loc="upper right")
    fig.tight_layout()
    return fig


def spark_run_figure(result, time_s=None, repetition=None):
    """Force, current and the spark events of one repetition over time.

    Parameters
    ----------
    result : SparkRateResult
        The result of ``pcspark.spark_rate``.
    time_s : array_like, optional
        Time of each step, s (default: the step index on the x axis).
    repetition : int, optional
        The repetition drawn (default: the first).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from .spark import SparkRateResult

    trace = _instance("result", result, SparkRateResult).trace(repetition)
    t = np.arange(result.steps) if time_s is None else finite_series("time_s", time_s, "s")
    if t.size != result.steps:
        raise ShapeError(f"time_s has {t.size} values: the run has {result.steps} steps")
    spark = trace["spark"].to_numpy()
    loss = trace["contact_loss"].to_numpy()
    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(8, 5))
    a1.plot(t, trace["force_n"].to_numpy(), lw=0.6, color="tab:blue")
    a1.plot(t[spark & ~loss], trace["force_n"].to_numpy()[spark & ~loss], "r.", ms=3, label="spark (spot boils)")
    a1.plot(t[loss], np.zeros(loss.sum()), "kx", ms=4, label="contact loss (arc)")
    a1.set_ylabel("contact force (N)")
    a1.legend(loc="upper right", fontsize=8)
    a2.plot(t, trace["current_a"].to_numpy(), lw=0.8, color="tab:orange")
    a2.set_ylabel("current (A)")
    a2.set_xlabel("time (s)" if time_s is not None else "step")
    a1.set_title(f"η = {result.eta:.4f} (expected {result.expected_eta:.4f})")
    fig.tight_layout()
    return fig


def grid_current_figure(run, max_points: int = 200_000):
    """Pantograph current over the run with the operating states marked (paper Figure 17).

    The instantaneous 50 Hz waveform is drawn thinned to at most ``max_points`` points (its
    envelope shape survives), the RMS envelope on top, the train speed on a second axis.

    Parameters
    ----------
    run : GridRun
        The result of ``pcspark.run_grid``.
    max_points : int, default 200000
        Most points of the waveform drawn.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from .grid import GridRun

    _instance("run", run, GridRun)
    max_points = integer("max_points", max_points, 1)
    s = run.series
    t = s["time_s"].to_numpy()
    stride = max(1, len(t) // max_points)
    fig, ax = plt.subplots(figsize=(11, 4.5))
    ax.plot(t[::stride], s["current_a"].to_numpy()[::stride], lw=0.3, color="tab:blue", alpha=0.6, label="i(t), 50 Hz")
    ax.plot(t, s["current_rms_a"].to_numpy(), lw=1.2, color="tab:red", label="RMS envelope")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("pantograph current (A)")
    top = ax.get_ylim()[1]
    for r in run.states.iter_rows(named=True):
        ax.axvline(r["start_s"], color="0.5", lw=0.6, ls=":")
        ax.text(r["start_s"] + 0.5 * r["duration_s"], top * 0.92, r["name"], ha="center", fontsize=9)
    speed = ax.twinx()
    speed.plot(t, s["speed_m_s"].to_numpy() * 3.6, color="k", lw=0.9, ls="--", label="speed")
    speed.set_ylabel("speed (km/h)")
    lines = ax.get_legend_handles_labels()
    more = speed.get_legend_handles_labels()
    ax.legend(lines[0] + more[0], lines[1] + more[1], loc="lower left", fontsize=8)
    ax.set_title("Contact current between pantograph and catenary (cf. paper Figure 17)")
    fig.tight_layout()
    return fig


__all__ = ["voltage_margin_figure", "spark_run_figure", "grid_current_figure"]


# --- pantograph–catenary dynamics -----------------------------------------------------------


def contact_force_figure(result, speed_kmh=None):
    """Contact force of every pantograph over position: raw and 20 Hz low-pass, window shaded.

    Parameters
    ----------
    result : DynamicsResult
        The result of ``pcspark.simulate``.
    speed_kmh : float, optional
        Train speed of the run, km/h, for the title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from .dynamics import DynamicsResult, low_pass

    _instance("result", result, DynamicsResult)
    if speed_kmh is not None and not math.isfinite(real("speed_kmh", speed_kmh, "km/h")):
        raise ParameterError(f"speed_kmh = {speed_kmh} km/h is out of range: allowed finite values in km/h")
    fig, ax = plt.subplots(figsize=(9, 4))
    fs = 1.0 / result.info["dt_s"]
    for p in range(len(result.stats)):
        c = result.contact_total.filter(result.contact_total["pantograph"] == p)
        x = c["x_m"].to_numpy()
        f = c["force_n"].to_numpy()
        ax.plot(x, f, lw=0.4, alpha=0.5, label=f"{result.pantograph_label(p)} raw")
        ax.plot(x, low_pass(f, 20.0, fs), lw=1.2, label=f"{result.pantograph_label(p)} 0–20 Hz")
    a, b = result.info["window_m"]
    ax.axvspan(a, b, color="0.9", zorder=0, label="evaluation window")
    ax.set_xlabel("position (m)")
    ax.set_ylabel("contact force (N)")
    if speed_kmh is not None:
        ax.set_title(f"{speed_kmh:g} km/h")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    return fig


def spectrum_figure(result):
    """Amplitude spectrum of the contact force in the evaluation window."""
    fig, ax = plt.subplots(figsize=(7, 4))
    a, b = result.info["window_m"]
    dt = result.info["dt_s"]
    for p in range(len(result.stats)):
        c = result.contact_total.filter((result.contact_total["pantograph"] == p) & result.contact_total["x_m"].is_between(a, b))
        f = c["force_n"].to_numpy()
        f = f - f.mean()
        amp = 2.0 * np.abs(np.fft.rfft(f * np.hanning(f.size))) / f.size
        freq = np.fft.rfftfreq(f.size, dt)
        ax.plot(freq, amp, lw=0.8, label=result.pantograph_label(p))
    ax.set_xlim(0, 40)
    ax.axvline(20.0, color="k", ls="--", lw=0.8)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("amplitude (N)")
    ax.legend()
    fig.tight_layout()
    return fig


def support_uplift_figure(result):
    """Uplift of every steady arm over time."""
    fig, ax = plt.subplots(figsize=(8, 4))
    for x, g in result.supports.group_by("support_x_m", maintain_order=True):
        ax.plot(g["time_s"].to_numpy(), 1e3 * g["uplift_m"].to_numpy(), lw=0.7)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("steady-arm uplift (mm)")
    fig.tight_layout()
    return fig


def static_profile_figure(static):
    """Shape-found heights of contact and messenger wire over the evaluation window."""
    fig, ax = plt.subplots(figsize=(9, 4))
    p = static.profile
    x = static.elasticity["x_m"].to_numpy()
    sel = p.filter(p["x_m"].is_between(x.min() - 1e-9, x.max() + 1e-9))
    ax.plot(sel["x_m"], sel["contact_z_m"], label="contact wire")
    ax.plot(sel["x_m"], sel["messenger_z_m"], label="messenger wire")
    d = static.droppers.filter(static.droppers["x_m"].is_between(x.min(), x.max()))
    for row in d.iter_rows(named=True):
        ax.axvline(row["x_m"], color="0.8", lw=0.6, zorder=0)
    ax.set_xlabel("position (m)")
    ax.set_ylabel("height above contact-wire support level (m)")
    ax.legend()
    fig.tight_layout()
    return fig


def elasticity_figure(static):
    """Static elasticity along a span."""
    fig, ax = plt.subplots(figsize=(7, 4))
    e = static.elasticity
    ax.plot(e["x_m"], e["elasticity_mm_n"], "o-", ms=3)
    ax.set_xlabel("position (m)")
    ax.set_ylabel("elasticity (mm/N)")
    fig.tight_layout()
    return fig


__all__ += [
    "contact_force_figure",
    "spectrum_figure",
    "support_uplift_figure",
    "static_profile_figure",
    "elasticity_figure",
]


# --- studies -------------------------------------------------------------------------------


def eta_vs_parameter_figure(table, parameter: str, *, group: str | None = None, paper=None):
    """η with its confidence interval against one varied parameter of a study table.

    Parameters
    ----------
    table : polars.DataFrame
        A study's results (``eta``, ``eta_ci_low``, ``eta_ci_high`` and the parameters).
    parameter : str
        The column on the x axis.
    group : str, optional
        A column whose values get one line each.
    paper : mapping, optional
        ``{value: η}`` of the paper's results, drawn beside.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import polars as pl

    _instance("table", table, pl.DataFrame)
    parameter = _column("parameter", parameter, table)
    if group is not None:
        group = _column("group", group, table)
    if paper is not None:
        if not isinstance(paper, Mapping):
            raise ShapeError(f"paper must be a mapping {{value: η}}, got {type(paper).__name__}")
        finite_series("paper values", list(paper.values()), "-")
    fig, ax = plt.subplots(figsize=(6.5, 4))
    groups = [(None, table)] if group is None else [(g, table.filter(table[group] == g)) for g in table[group].unique(maintain_order=True)]
    for g, t in groups:
        x = t[parameter].to_list()
        labels = [str(v) for v in x]
        numeric = all(isinstance(v, (int, float)) for v in x)
        pos = np.asarray(x, float) if numeric else np.arange(len(x))
        eta = t["eta"].to_numpy()
        err = np.vstack([eta - t["eta_ci_low"].to_numpy(), t["eta_ci_high"].to_numpy() - eta])
        ax.errorbar(pos, eta, yerr=err, marker="o", capsize=3, label="pcspark" if g is None else f"{group} = {g}")
        if not numeric:
            ax.set_xticks(pos, labels, rotation=30 if len(x) > 5 else 0)
    if paper:
        keys = list(paper)
        numeric = all(isinstance(k, (int, float)) for k in keys)
        px = np.asarray(keys, float) if numeric else np.arange(len(keys))
        ax.plot(px, list(paper.values()), "s--", color="tab:red", label="paper")
    ax.set_xlabel(parameter)
    ax.set_ylabel("spark rate η")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


#: What a location map can show: (bar label, y axis label, title) per weight.
_LOCATION_WEIGHTS = {
    "eta": ("η per {w:.2g} m bin (Σ = {total:.4g})", "η contribution", "Spark location map"),
    "arc_energy": ("arc energy per {w:.2g} m bin (Σ = {total:.4g} J)", "arc energy per repetition (J)", "Arc energy location map"),
}


def location_map_figure(location_eta, span_m: float, droppers_m, *, label: str = "", weight: str = "eta"):
    """η (or arc energy) per position in the span with the droppers and supports marked.

    Parameters
    ----------
    location_eta : array_like
        Per bin of the position in the span: η (a study's ``location_eta``, bins sum to η) or,
        with ``weight="arc_energy"``, the arc energy in J per repetition (a study's
        ``location_arc_energy_j``).
    span_m : float
        Span length, m.
    droppers_m : array_like
        Dropper positions from the support, m.
    label : str, optional
        Added to the title.
    weight : {"eta", "arc_energy"}
        What the bins hold.

    Returns
    -------
    matplotlib.figure.Figure
    """
    weight = text("weight", weight)
    if weight not in _LOCATION_WEIGHTS:
        raise ParameterError(f"weight = {weight!r} is not one of {', '.join(_LOCATION_WEIGHTS)}")
    bar_label, y_label, title = _LOCATION_WEIGHTS[weight]
    loc = finite_series("location_eta", location_eta, "-")
    if loc.size == 0:
        raise ShapeError("location_eta is empty: it needs at least one bin")
    span_m = positive("span_m", span_m, "m")
    droppers_m = finite_series("droppers_m", droppers_m, "m")
    label = text("label", label)
    width = span_m / loc.size
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.bar((np.arange(loc.size) + 0.5) * width, loc, width=width * 0.95, color="tab:blue", label=bar_label.format(w=width, total=loc.sum()))
    for i, d in enumerate(droppers_m):
        ax.axvline(d, color="tab:gray", ls=":", lw=1, label="dropper" if i == 0 else None)
    for i, s in enumerate((0.0, span_m)):
        ax.axvline(s, color="k", lw=1.5, label="support" if i == 0 else None)
    ax.set_xlabel("position in the span (m from the support)")
    ax.set_ylabel(y_label)
    ax.set_title(f"{title} {label}".strip())
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    return fig


#: Marker style of each kind of line feature in :func:`line_map_figure`.
_FEATURE_STYLE = {
    "support": {"color": "k", "ls": "-", "lw": 1.2},
    "dropper": {"color": "tab:gray", "ls": ":", "lw": 0.6},
    "defect": {"color": "tab:red", "ls": "--", "lw": 1.5},
    "survey": {"color": "tab:orange", "ls": "-.", "lw": 1.2},
    "overlap": {"color": "tab:green", "ls": "-", "lw": 1.5},
}


def _draw_features(ax, features, *, labelled: bool) -> None:
    """The line's features on an axis along the line: a line per point, an overlap as the
    stretch it covers; with ``labelled`` each kind once in the legend."""
    seen = set()
    for x, x_end, kind in zip(features["x_m"], features["x_end_m"], features["kind"]):
        style = _FEATURE_STYLE.get(kind, {"color": "tab:purple", "ls": "--", "lw": 1.0})
        name = kind if labelled and kind not in seen else None
        if x_end > x:  # an overlap: the stretch where two wires run side by side
            ax.axvspan(x, x_end, color=style["color"], alpha=0.12, lw=0, label=name, zorder=0)
        else:
            ax.axvline(x, **style, label=name, zorder=3 if kind in ("defect", "survey") else 1)
        seen.add(kind)


def _bin_axes(bins, *, two_panels: bool):
    """One or two stacked axes sharing the position axis for a line map's bins, with the bins'
    starts (m) and their width (m)."""
    fig, axes = plt.subplots(
        2 if two_panels else 1, 1, figsize=(9, 5.5 if two_panels else 3.5), sharex=True, squeeze=False
    )
    x0 = bins["x_start_m"].to_numpy()
    return fig, axes, x0, float(bins["x_end_m"][0] - bins["x_start_m"][0])


def line_map_figure(line_map, *, label: str = ""):
    """Sparks and arcs along the line: η per bin (and the arc energy per bin, when the map has
    arcs) against the position, the line's features marked and the bins outside the evaluation
    window greyed.

    Parameters
    ----------
    line_map : pcspark.linemap.LineMap
        From :func:`pcspark.linemap.line_map`.
    label : str, optional
        Added to the title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from .linemap import LineMap

    line_map = _instance("line_map", line_map, LineMap)
    label = text("label", label)
    b = line_map.bins
    arcs = "arc_energy_j" in b.columns
    fig, axes, x0, width = _bin_axes(b, two_panels=arcs)
    colours = np.where(b["in_window"].to_numpy(), "tab:blue", "lightgray")
    panels = [("eta", "local η")] + ([("arc_energy_j", "arc energy per repetition (J)")] if arcs else [])
    for ax, (column, y_label) in zip(axes[:, 0], panels):
        ax.bar(x0 + width / 2, b[column].to_numpy(), width=width * 0.95, color=colours, zorder=2)
        ax.set_ylabel(y_label)
        _draw_features(ax, line_map.features, labelled=True)
    axes[0, 0].set_title(f"Sparks and arcs along the line {label}".strip())
    axes[0, 0].legend(fontsize=7, loc="upper right", ncol=3)
    axes[-1, 0].set_xlabel("position along the line (m)")
    fig.tight_layout()
    return fig


__all__ += ["line_map_figure"]


def wear_map_figure(line_map, *, label: str = ""):
    """The energies that wear wire and strip along the line: per bin, friction work, Joule heat
    and arc energy per km of travel stacked (a line map made with ``wear=``), and, when the map
    has wear coefficients, the contact wire's section loss per 10⁵ passes; the line's features
    marked and the bins outside the evaluation window greyed.

    Parameters
    ----------
    line_map : pcspark.linemap.LineMap
        From :func:`pcspark.linemap.line_map` with ``wear=``.
    label : str, optional
        Added to the title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from .linemap import LineMap
    from .wear import ENERGY_COLUMNS, WEAR_COLUMNS

    line_map = _instance("line_map", line_map, LineMap)
    label = text("label", label)
    b = line_map.bins
    if not set(ENERGY_COLUMNS) <= set(b.columns):
        raise ParameterError("line_map has no wear energies: make it with line_map(..., wear={...})")
    worn = WEAR_COLUMNS[0] in b.columns
    fig, axes, x0, width = _bin_axes(b, two_panels=worn)
    alpha = np.where(b["in_window"].to_numpy(), 1.0, 0.3)
    bottom = np.zeros(b.height)
    for column, colour in zip(ENERGY_COLUMNS, ("tab:blue", "tab:orange", "tab:red")):
        y = b[column].to_numpy() / 1e3
        for a in (1.0, 0.3):
            m = alpha == a
            axes[0, 0].bar(x0[m] + width / 2, y[m], width=width * 0.95, bottom=bottom[m], color=colour, alpha=a,
                           label=column.replace("_j_per_km", "") if a == 1.0 else None)
        bottom += y
    axes[0, 0].set_ylabel("energy (kJ per km of travel)")
    axes[0, 0].legend(fontsize=7, loc="upper right", ncol=3)
    if worn:
        axes[1, 0].bar(x0 + width / 2, b[WEAR_COLUMNS[0]].to_numpy(), width=width * 0.95, color=np.where(alpha == 1.0, "tab:brown", "lightgray"))
        axes[1, 0].set_ylabel("wire section loss\n(mm² per 10⁵ passes)")
    for ax in axes[:, 0]:
        _draw_features(ax, line_map.features, labelled=False)
    axes[0, 0].set_title(f"Wear energies along the line {label}".strip())
    axes[-1, 0].set_xlabel("position along the line (m)")
    fig.tight_layout()
    return fig


__all__ += ["wear_map_figure"]
