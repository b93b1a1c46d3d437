"""Commands of the spark model: voltage-margin, spark-rate, materials."""

from __future__ import annotations

import json
import sys

import click
import polars as pl

from .. import materials as _materials
from .._arrays import integer, limit
from ..series import read_series
from ..spark import spark_rate, voltage_margin
from . import main


def _save(fig, path):
    fig.savefig(path, dpi=120)
    click.echo(f"wrote {path}")


@main.command("voltage-margin")
@click.option("--speed-kmh", default=300.0, show_default=True, help="Train speed, km/h.")
@click.option("--contact-width-m", default=0.025, show_default=True, help="Actual contact width l0, m.")
@click.option("--amplitude-v", default=27.5e3, show_default=True, help="Sine amplitude U_m, V.")
@click.option("--frequency-hz", default=50.0, show_default=True, help="Supply frequency, Hz.")
@click.option("--breakdown-v", default=20.0, show_default=True, help="Breakdown voltage, V.")
@click.option("--json", "as_json", is_flag=True, help="Print JSON.")
@click.option("--plot", type=click.Path(dir_okay=False), help="Write the paper's Figure 8 to this PNG.")
def voltage_margin_cmd(speed_kmh, contact_width_m, amplitude_v, frequency_hz, breakdown_v, as_json, plot):
    """Minimum supply-voltage difference ΔU_m over a cycle (eq. 10)."""
    m = voltage_margin(
        speed_kmh=speed_kmh,
        contact_width_m=contact_width_m,
        amplitude_v=amplitude_v,
        frequency_hz=frequency_hz,
        breakdown_v=breakdown_v,
    )
    if as_json:
        out = {
            "min_voltage_v": m.min_voltage_v,
            "min_t0_s": m.min_t0_s,
            "detachment_s": m.detachment_s,
            "breakdown_v": breakdown_v,
            "sparks_possible": m.sparks_possible,
        }
        click.echo(json.dumps(out))
    else:
        click.echo(f"detachment time Δt = {m.detachment_s:.6g} s")
        click.echo(f"minimum ΔU_m = {m.min_voltage_v:.3f} V at t0 = {m.min_t0_s * 1e3:.4f} ms into the cycle")
        verdict = "exceeds" if m.sparks_possible else "is below"
        click.echo(f"the minimum {verdict} the breakdown voltage of {breakdown_v:g} V")
    if plot:
        from ..plot import voltage_margin_figure

        _save(voltage_margin_figure(m), plot)


def _run_with_progress(force, current, repetitions, **kw):
    repetitions = integer("repetitions", repetitions, 1, limit("repetitions"))
    batch = max(1, repetitions // 50) if repetitions >= 50 else repetitions
    with click.progressbar(length=repetitions, label="repetitions", file=sys.stderr) as bar:
        done = [0]

        def progress(n, total):
            bar.update(n - done[0])
            done[0] = n

        return spark_rate(force, current, repetitions=repetitions, batch=batch, progress=progress, **kw)


@main.command("spark-rate")
@click.option("--input", "input_path", required=True, type=click.Path(dir_okay=False), help="CSV or Parquet with time, force and current columns.")
@click.option("--material", default="paper", show_default=True, help="Contact-wire material (see `pcspark materials`).")
@click.option("--strip", default="metal-impregnated-carbon", show_default=True, help="Strip material.")
@click.option("--hardness-pa", type=float, help="Override the hardness H, Pa.")
@click.option("--hardness-basis", type=click.Choice(_materials.HARDNESS_BASES), default=_materials.DEFAULT_HARDNESS_BASIS, show_default=True, help="Which hardness an alloy's H is (docs/model.md).")
@click.option("--repetitions", default=10, show_default=True, help="Monte Carlo repetitions.")
@click.option("--seed", default=0, show_default=True, help="Random seed.")
@click.option("--threads", type=int, help="Worker threads (default: all cores).")
@click.option("--force-column", help="Name of the force column (N).")
@click.option("--current-column", help="Name of the current column (A).")
@click.option("--json", "as_json", is_flag=True, help="Print JSON.")
@click.option("--plot", type=click.Path(dir_okay=False), help="Write force, current and sparks to this PNG.")
def spark_rate_cmd(input_path, material, strip, hardness_pa, hardness_basis, repetitions, seed, threads, force_column, current_column, as_json, plot):
    """Spark rate η = p/k of a contact-force and current series (Figure 13, eq. 16)."""
    data = read_series(input_path, force_column=force_column, current_column=current_column)
    r = _run_with_progress(
        data["force_n"].to_numpy(),
        data["current_a"].to_numpy(),
        repetitions,
        material=material,
        strip=strip,
        hardness_pa=hardness_pa,
        hardness_basis=hardness_basis,
        seed=seed,
        n_threads=threads,
    )
    if as_json:
        out = {
            "eta": r.eta,
            "eta_ci": list(r.eta_ci),
            "expected_eta": r.expected_eta,
            "contact_loss_fraction": r.contact_loss_fraction,
            "steps": r.steps,
            "repetitions": r.repetitions,
            "seed": r.seed,
            "material": r.parameters["material"],
            "hardness_pa": r.parameters["hardness_pa"],
            "hardness_basis": r.parameters["hardness_basis"],
        }
        click.echo(json.dumps(out))
    else:
        click.echo(f"steps k = {r.steps}, repetitions = {r.repetitions}, material = {r.parameters['material']}")
        click.echo(f"spark rate η = {r.eta:.5f}  (95 % CI {r.eta_ci[0]:.5f} – {r.eta_ci[1]:.5f})")
        click.echo(f"expected η (exact) = {r.expected_eta:.5f}; contact loss = {100 * r.contact_loss_fraction:.3f} %")
    if plot:
        from ..plot import spark_run_figure

        _save(spark_run_figure(r, time_s=data["time_s"].to_numpy()), plot)


@main.command("materials")
@click.option("--hardness-basis", type=click.Choice(_materials.HARDNESS_BASES), default=_materials.DEFAULT_HARDNESS_BASIS, show_default=True, help="Which hardness the alloys' H is (docs/model.md).")
@click.option("--json", "as_json", is_flag=True, help="Print JSON.")
def materials_cmd(hardness_basis, as_json):
    """List the built-in contact-wire and strip materials with their sources.

    H is eq. 9's hardness in the heated spot on the chosen basis; vickers_hv is the alloy's
    hard-drawn hardness it is derived from; "given" marks the paper's own materials."""
    wires, strips = _materials.wire_materials(hardness_basis), _materials.strip_materials()
    if as_json:
        click.echo(json.dumps({"wires": wires.to_dicts(), "strips": strips.to_dicts()}))
        return
    with pl.Config(tbl_rows=-1, tbl_cols=-1, fmt_str_lengths=60, tbl_width_chars=250):
        click.echo(f"contact wires, H on the {hardness_basis} basis:")
        mpa = (pl.col("hardness_pa") / 1e6).round(1).alias("hardness_mpa")
        click.echo(wires.with_columns(mpa).drop("hardness_pa").select("name", "family", "hardness_mpa", "vickers_hv", "hardness_basis", pl.exclude("name", "family", "hardness_mpa", "vickers_hv", "hardness_basis")))
        click.echo(strips)
