"""``pcspark line-map``: where on a line it sparks and whether its current collection passes."""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import click
import numpy as np
import polars as pl

from .. import dynamics as _dyn
from .. import linemap as _lm
from ..acceptance import AssessmentLimits, FM_CURVES, assessment
from ..errors import ConfigError
from ..series import read_record
from . import main
from .dynamics import _progress, _wind_overrides

#: The files ``line-map`` writes into its output directory (and ``worst_wear.csv``, the worst
#: places by wear, or by arc energy without wear coefficients).
OUTPUTS = ("line_map.parquet", "worst.csv", "per_km.parquet", "assessment.parquet")


def _current(spec: str | None, dt_s: float, steps: int):
    """The pantograph current of ``--current`` on ``steps`` steps of ``dt_s``: a number (A),
    ``grid:Tn`` (the state's mean), ``grid-series:Tn`` or a CSV/Parquet file (time_s,
    current_a), a series cycled or cut to the run's length."""
    from ..study.chain import current_values
    from ..study.schema import validate_case, with_defaults

    try:
        value = float(spec)
    except ValueError:
        value = spec
    case = with_defaults(validate_case({"current": value}, "--current"))
    values = current_values(case, dt_s)
    return values if np.ndim(values) == 0 else values[np.arange(steps) % values.size]


@main.command("line-map")
@click.argument("line", type=click.Path(exists=True, dir_okay=False))
@click.option("--speed-kmh", type=float, help="Train speed, km/h (with --record: default the record's speed_kmh).")
@click.option("--current", "current", help="Pantograph current: A, grid:Tn, grid-series:Tn or a file (time_s, current_a); with --record default its current_a.")
@click.option("--material", default="paper", show_default=True, help="Contact-wire material.")
@click.option("--repetitions", type=int, default=50, show_default=True, help="Monte Carlo repetitions.")
@click.option("--seed", type=int, default=1, show_default=True, help="Random seed.")
@click.option("--bin-m", type=float, default=5.0, show_default=True, help="Bin width along the line, m.")
@click.option("--wind", "wind_name", help="Paper Table 4 wind condition W1–W6 on the line.")
@click.option("--wind-seed", type=int, default=None, help="Seed of the turbulent wind field (default 0).")
@click.option("--record", "record_file", type=click.Path(exists=True, dir_okay=False), help="An inspection record (time_s, x_m, force_n[, current_a, speed_kmh, gap_m, contact_loss]) in the place of the dynamics.")
@click.option("--supply", type=click.Choice(list(FM_CURVES)), default="ac", show_default=True, help="Supply system of the assessment.")
@click.option("--uplift-limit-mm", type=float, help="Largest steady-arm uplift of the line's design, mm (the assessment judges it).")
@click.option("--worst", "n_worst", type=int, default=10, show_default=True, help="How many worst places.")
@click.option("--friction-coefficient", type=float, default=None, help="Friction coefficient of strip on wire (default 0.22, He et al. 1998).")
@click.option("--wire-wear", help="Wear law of the contact wire: K_FRICTION,K_JOULE,K_ARC in mm²·m/J (no default: none is public).")
@click.option("--strip-wear", help="Wear law of the strips: K_FRICTION,K_JOULE,K_ARC in mm/J.")
@click.option("--section-mm2", type=float, help="The contact wire's section, mm² (with --wire-wear and --limit-mm2: passes until the limit).")
@click.option("--limit-mm2", type=float, help="The section at which the wire is replaced, mm².")
@click.option("--out", required=True, type=click.Path(file_okay=False), help="Output directory.")
@click.option("--plot", is_flag=True, help="Also write DIR/line_map.png.")
@click.option("--json", "as_json", is_flag=True, help="Print the worst places and the assessment as JSON.")
@click.option("--quiet", is_flag=True, help="No progress display.")
def line_map_cmd(line, speed_kmh, current, material, repetitions, seed, bin_m, wind_name, wind_seed, record_file, supply, uplift_limit_mm, n_worst,
                 friction_coefficient, wire_wear, strip_wear, section_mm2, limit_mm2, out, plot, as_json, quiet):
    """Where on LINE (a catenary or line TOML) it sparks and arcs, bin by bin, its worst places
    and an EN 50367 assessment: from the dynamics at --speed-kmh (window after window where the
    file has a travelling window), or from an inspection --record. Writes DIR/line_map.parquet,
    worst.csv, per_km.parquet, assessment.parquet (and line_map.png, wear_map.png with --plot);
    the wear energies per bin always, the wear with --wire-wear / --strip-wear."""
    spark = {"material": material, "repetitions": repetitions, "seed": seed}
    wear = _wear_options(friction_coefficient, wire_wear, strip_wear, section_mm2, limit_mm2)
    if record_file is not None:
        if wind_name is not None or wind_seed is not None:
            raise click.UsageError("--wind and --wind-seed do not apply to a --record")
        record = read_record(record_file)
        if speed_kmh is None and "speed_kmh" not in record.columns:
            raise click.UsageError("--speed-kmh is required: the record has no speed_kmh column")
        speed_kmh = speed_kmh if speed_kmh is not None else float(record["speed_kmh"].mean())
        dt_s = float((record["time_s"][-1] - record["time_s"][0]) / (record.height - 1))
        current_a = None if current is None else _current(current, dt_s, record.height)
        features = _lm.line_features(Path(line))
        m = _lm.record_map(record, current_a, speed_kmh=speed_kmh, bin_m=bin_m, features=features, wear=wear, **spark)
    else:
        if speed_kmh is None or current is None:
            raise click.UsageError("--speed-kmh and --current are required (or give a --record)")
        overrides = _wind_overrides(wind_name, wind_seed, None, None)
        run = _dyn.simulate(_dyn.config_text(Path(line)), speed_kmh, overrides=overrides, progress=None if quiet else _progress(Path(line).stem))
        steps = run.contact_total.filter(pl.col("pantograph") == 0).height
        points = _lm.contact_points(run, _current(current, float(run.info["dt_s"]), steps), speed_kmh=speed_kmh, **spark)
        m = _lm.line_map(run, points, bin_m=bin_m, features=_lm.line_features(Path(line), overrides, result=run), wear=wear)
    limits = AssessmentLimits(supply=supply, uplift_mm=uplift_limit_mm)
    whole = assessment(m, speed_kmh=speed_kmh, limits=limits)
    table = pl.concat([whole.insert_column(0, pl.Series("km", [None] * whole.height, dtype=pl.Int64)), assessment(m, speed_kmh=speed_kmh, limits=limits, per_km=True)])
    worst = m.worst(n_worst)
    by_wear = "wire_wear_mm2_per_100k_passes" if wire_wear is not None else "arc_j_per_km"
    worst_wear = m.worst(n_worst, by=by_wear)
    _write_outputs(Path(out), m, {OUTPUTS[1]: worst, "worst_wear.csv": worst_wear}, table, plot)
    summary = m.window_summary()
    if as_json:
        payload = {"line": line, "speed_kmh": speed_kmh, "window": summary, "worst": worst.to_dicts(), "worst_wear": worst_wear.to_dicts(), "assessment": whole.to_dicts(), "out": str(out)}
        click.echo(json.dumps(payload, indent=2))
    else:
        _print(summary, worst, whole)
        _print_wear(worst_wear.head(3), by_wear)


def _wear_options(friction_coefficient, wire_wear, strip_wear, section_mm2, limit_mm2) -> dict:
    """The line map's ``wear`` options of the command's flags."""
    options = {} if friction_coefficient is None else {"friction_coefficient": friction_coefficient}
    for flag, key, value in (("--wire-wear", "wire", wire_wear), ("--strip-wear", "strip", strip_wear)):
        if value is not None:
            parts = value.split(",")
            try:
                k = [float(p) for p in parts]
            except ValueError:
                k = []
            if len(k) != 3:
                raise click.UsageError(f"{flag} = {value!r}: give K_FRICTION,K_JOULE,K_ARC (three numbers)")
            options[key] = dict(zip(("k_friction", "k_joule", "k_arc"), k))
    for key, value in (("section_mm2", section_mm2), ("limit_mm2", limit_mm2)):
        if value is not None:
            options[key] = value
    return options


def _write_outputs(out: Path, m, worst: dict[str, pl.DataFrame], table: pl.DataFrame, plot: bool) -> None:
    """Every output written into a scratch directory first, then moved into ``out`` file by
    file, so that an interrupted run leaves no half-written file."""
    out.mkdir(parents=True, exist_ok=True)
    scratch = out / f".line-map-{os.getpid()}"
    scratch.mkdir(exist_ok=True)
    try:
        m.bins.write_parquet(scratch / OUTPUTS[0])
        for name, frame in worst.items():
            frame.write_csv(scratch / name)
        m.per_km().write_parquet(scratch / OUTPUTS[2])
        table.write_parquet(scratch / OUTPUTS[3])
        names = [OUTPUTS[0], *worst, *OUTPUTS[2:]]
        if plot:
            from ..plot import line_map_figure, wear_map_figure

            line_map_figure(m).savefig(scratch / "line_map.png", dpi=120)
            wear_map_figure(m).savefig(scratch / "wear_map.png", dpi=120)
            names += ["line_map.png", "wear_map.png"]
        for name in names:
            os.replace(scratch / name, out / name)
        click.echo(f"wrote {', '.join(str(out / n) for n in names)}", err=True)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def _print_wear(worst: pl.DataFrame, by: str) -> None:
    click.echo(f"worst places by {by}:")
    for row in worst.iter_rows(named=True):
        click.echo(f"  {row['x_start_m']:9.1f}–{row['x_end_m']:<9.1f} m  {row[by]:.4g}  {row['what']}")


def _print(summary: dict, worst: pl.DataFrame, whole: pl.DataFrame) -> None:
    line = f"evaluation window: η = {summary['eta']:.4g} over {summary['steps']} steps"
    if "nq_pct" in summary:
        line += f", NQ = {summary['nq_pct']:.3g} %, {summary['arcs']:.3g} arcs, {summary['arc_energy_j']:.3g} J per pass"
    click.echo(line)
    click.echo("worst places:")
    for row in worst.iter_rows(named=True):
        extra = f"  NQ {row['nq_pct']:6.3f} %  arc energy {row['arc_energy_j']:8.2f} J" if "nq_pct" in row else ""
        click.echo(f"  {row['x_start_m']:9.1f}–{row['x_end_m']:<9.1f} m  η {row['eta']:.4f}{extra}  {row['what']}")
    click.echo("assessment (EN 50367 / TSI ENE):")
    for row in whole.iter_rows(named=True):
        value = "—" if row["value"] is None else f"{row['value']:.4g}"
        click.echo(f"  {row['criterion']:40s} {value:>10s} {row['unit']:3s} limit {row['limit']:20s} {row['verdict']:5s} ({row['source']})")


__all__ = ["OUTPUTS", "line_map_cmd"]
