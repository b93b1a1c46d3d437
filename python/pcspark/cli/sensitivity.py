"""The ``pcspark sensitivity`` command: which parameters of a study drive its output."""

from __future__ import annotations

import json

import click

from . import main


def _cell(value) -> str:
    return f"{value:9.4f}" if value is not None else f"{'-':>9}"


@main.command("sensitivity")
@click.argument("directory", type=click.Path(exists=True, file_okay=False))
@click.option("--output", default="eta", show_default=True, help="The results column to analyse.")
@click.option("--parameters", help="Comma-separated inputs of a study without a sampling plan (default: its varied case keys).")
@click.option("--plan", "plan_path", type=click.Path(exists=True, dir_okay=False), help="The study's plan.json (default: DIRECTORY/plan.json).")
@click.option("--json", "as_json", is_flag=True, help='Print {"output", "method", "parameters": [{"name", "s1", "s1_conf", "st", "st_conf", ...}]}.')
@click.option("--plot", type=click.Path(dir_okay=False), help="Write a bar chart of the indices to this PNG.")
def sensitivity_cmd(directory, output, parameters, plan_path, as_json, plot):
    """Sobol indices (Saltelli plan), Morris elementary effects (Morris plan) and standardised
    regression coefficients (any study) of a study directory's results.parquet."""
    from ..study.sensitivity import analyse, figure

    result = analyse(directory, output, parameters=parameters.split(",") if parameters else None, plan_path=plan_path)
    if plot:
        fig = figure(result)
        fig.savefig(plot, dpi=120)
    if as_json:
        click.echo(json.dumps(result))
        return
    click.echo(f"sensitivity of {output} ({result['method']}, {result['cases']} cases, regression R² = {result['r2']:.3f})")
    columns = {"saltelli": ("s1", "s1_conf", "st", "st_conf"), "morris": ("mu_star", "mu_star_conf", "sigma")}.get(result["method"], ())
    labels = {"s1": "S1", "s1_conf": "±S1", "st": "ST", "st_conf": "±ST", "mu_star": "μ*", "mu_star_conf": "±μ*", "sigma": "σ"}
    click.echo(f"{'parameter':24}" + "".join(f"{labels[c]:>9}" for c in columns) + f"{'SRC':>9}")
    for p in result["parameters"]:
        click.echo(f"{p['name']:24}" + "".join(_cell(p[c]) for c in columns) + _cell(p["src"]))
    if plot:
        click.echo(f"wrote {plot}")
