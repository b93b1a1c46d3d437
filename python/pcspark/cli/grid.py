"""The ``pcspark grid`` command: the vehicle–grid run of a TOML configuration."""

from __future__ import annotations

import json

import click

from ..grid import run_grid
from ..study.paper import PAPER_STATE_CURRENTS_A
from . import main


@main.command("grid")
@click.argument("config", type=click.Path(exists=True, dir_okay=False))
@click.option("--out", type=click.Path(dir_okay=False), help="Write the recorded series to this Parquet file.")
@click.option("--plot", type=click.Path(dir_okay=False), help="Write the paper's Figure 17 to this PNG.")
@click.option("--json", "as_json", is_flag=True, help="Print the per-state summary as JSON.")
def grid_cmd(config, out, plot, as_json):
    """Pantograph current of a train through a speed schedule (paper section 3.2, Figure 17)."""
    run = run_grid(config)
    if out:
        run.series.write_parquet(out)
    if plot:
        from ..plot import grid_current_figure

        grid_current_figure(run).savefig(plot, dpi=120)
    if as_json:
        click.echo(json.dumps(run.summary()))
        return
    click.echo(f"{'state':6} {'duration s':>10} {'mean I A':>9} {'paper A':>8} {'mean P MW':>10}")
    for r in run.states.iter_rows(named=True):
        paper = PAPER_STATE_CURRENTS_A.get(r["name"])
        paper_txt = f"{paper:8.2f}" if paper is not None else f"{'-':>8}"
        click.echo(f"{r['name']:6} {r['duration_s']:10.1f} {r['mean_current_a']:9.2f} {paper_txt} {r['mean_power_w'] / 1e6:10.3f}")
    ratio = run.simulated_s / run.wall_s
    click.echo(f"simulated {run.simulated_s:.1f} s in {run.wall_s:.2f} s wall ({ratio:.0f}× real time); energy balance error {run.energy_balance_rel_error:.2e}")
    for path in (out, plot):
        if path:
            click.echo(f"wrote {path}")
