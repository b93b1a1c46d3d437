"""The chained commands: ``pcspark study``, ``pcspark reproduce`` and ``pcspark demo``."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import click
import polars as pl

from . import main

#: The columns printed for a study (the parquet file has them all).
_SHOWN = ("std_n", "std_unfiltered_n", "eta", "eta_ci_low", "eta_ci_high", "arcs_per_km", "arc_energy_j_per_km", "nq_pct", "wall_s")


class _Bar:
    """A click progress bar (cases finished, failed, time left) fed by ``Study.run``'s
    ``progress(done, total, failed)`` callbacks."""

    def __init__(self, label: str):
        self.label, self.bar, self.done = label, None, 0

    def __call__(self, done: int, total: int, failed: int = 0) -> None:
        if self.bar is None:
            self.bar = click.progressbar(length=total, label=self.label, file=sys.stderr, show_pos=True, show_eta=True)
            self.bar.__enter__()
        if failed:
            self.bar.label = f"{self.label} ({failed} failed)"
        self.bar.update(done + failed - self.done)
        self.done = done + failed

    def close(self) -> None:
        if self.bar is not None:
            self.bar.__exit__(None, None, None)
            self.bar = None


def _client(scheduler: str | None):
    if scheduler is None:
        return None
    from dask.distributed import Client

    return Client(scheduler)


def _varied(table: pl.DataFrame) -> list[str]:
    from ..study.run import RESULT_COLUMNS
    from ..study.schema import CASE_KEYS

    scalar = (pl.Struct, pl.List)
    return [c for c in table.columns if c in CASE_KEYS and c not in RESULT_COLUMNS and not isinstance(table[c].dtype, scalar) and table[c].n_unique() > 1]


def _study_plots(table: pl.DataFrame, cases: list[dict], out: Path) -> list[Path]:
    from ..plot import eta_vs_parameter_figure, location_map_figure
    from ..study.chain import span_layout

    written = []
    for name in _varied(table):
        path = out / f"eta_vs_{name}.png"
        eta_vs_parameter_figure(table, name).savefig(path, dpi=120)
        written.append(path)
    done = [i for i, loc in enumerate(table["location_eta"].to_list()) if loc is not None] if "location_eta" in table.columns else []
    if not done:
        return written
    span, droppers = span_layout(cases[done[0]])
    for column, weight, name in (("location_eta", "eta", "location_map.png"), ("location_arc_energy_j", "arc_energy", "arc_energy_map.png")):
        if column in table.columns:
            path = out / name
            location_map_figure(table[column][done[0]].to_list(), span, droppers, label=f"(case {done[0]})", weight=weight).savefig(path, dpi=120)
            written.append(path)
    return written


@main.command("study")
@click.argument("study_file", type=click.Path(exists=True, dir_okay=False))
@click.option("--out", required=True, type=click.Path(file_okay=False), help="Output directory (store, cache, results.parquet).")
@click.option("--workers", type=int, help="Cases run side by side (default: every core).")
@click.option("--scheduler", help="Dask scheduler address tcp://HOST:PORT (beyond this machine).")
@click.option("--json", "as_json", is_flag=True, help="Print the results as JSON rows.")
@click.option("--plot", is_flag=True, help="Write η against each varied parameter and the location map to DIR.")
@click.option("--retry-failed", is_flag=True, help="Run again the cases stored as failed.")
@click.option("--arcs", is_flag=True, help="Write every case's arc events to DIR/arcs.parquet.")
@click.option("--line-map", "line_maps", is_flag=True, help="Write every case's line map (its evaluation window) to DIR/line_maps/<case key>.parquet.")
def study_cmd(study_file, out, workers, scheduler, as_json, plot, retry_failed, arcs, line_maps):
    """Run (or resume) a study: dynamics + current + spark rate for every case of STUDY_FILE."""
    from ..study.run import make_study, run_study

    out = Path(out)
    bars = _Bar("dynamics runs"), _Bar("cases")
    client = _client(scheduler)
    try:
        table = run_study(study_file, out=out, workers=workers, client=client, progress=bars[1], dynamics_progress=bars[0], retry_failed=retry_failed,
                          arcs=arcs, line_maps=line_maps)
    finally:
        for bar in bars:
            bar.close()
        if client is not None:
            client.close()
    if "error" in table.columns:
        failed = table.filter(pl.col("error").is_not_null()).height
        if failed:
            click.echo(f"pcspark: {failed} case(s) failed (their `error` column says why; --retry-failed reruns them)", err=True)
    if as_json:
        click.echo(json.dumps(table.drop("location_eta", "location_arc_energy_j", strict=False).to_dicts()))
    else:
        shown = [c for c in (*_varied(table), *_SHOWN, "error") if c in table.columns]
        with pl.Config(tbl_rows=-1, tbl_cols=-1, float_precision=5, tbl_width_chars=250, fmt_str_lengths=40):
            click.echo(table.select(shown))
        click.echo(f"wrote {out / 'results.parquet'}" + (f" and {out / 'arcs.parquet'}" if arcs else ""))
    if plot:
        for path in _study_plots(table, make_study(study_file, out).cases, out):
            click.echo(f"wrote {path}", err=as_json)


@main.command("reproduce")
@click.option("--out", default="reproduction", show_default=True, type=click.Path(file_okay=False), help="Output directory.")
@click.option("--quick", is_flag=True, help="Coarser numerics and fewer repetitions (same tables).")
@click.option("--workers", type=int, help="Cases run side by side (default: every core).")
@click.option("--json", "as_json", is_flag=True, help="Print the tables as one JSON object.")
def reproduce_cmd(out, quick, workers, as_json):
    """The paper's studies (Tables 3, 5, 6, 7, Figures 15–20) beside the paper's numbers."""
    from ..study.reproduce import reproduce

    bars = _Bar("dynamics runs"), _Bar("cases")
    try:
        result = reproduce(out=Path(out), quick=quick, workers=workers, progress=bars[1], dynamics_progress=bars[0])
    finally:
        for bar in bars:
            bar.close()
    if as_json:
        click.echo(json.dumps(result.to_json()))
    else:
        click.echo(result.summary())
        click.echo(f"wrote {Path(out) / 'report.md'} and {len(result.figures)} figures in {result.wall_s:.0f} s")


@main.command("demo")
@click.option("--plot", default="pcspark_demo.png", show_default=True, type=click.Path(dir_okay=False), help="Where to write the figure.")
@click.option("--out", default=None, type=click.Path(file_okay=False), help="Study directory (default: a temporary one).")
def demo_cmd(plot, out):
    """A short chained case: EN 50318:2002 catenary at 300 km/h with a 1 mm irregularity
    (dynamics), the T5 state of the shipped train (grid current) and the spark rate."""
    import tempfile

    from ..study.reproduce import demo

    with tempfile.TemporaryDirectory() as tmp:
        result = demo(Path(out or tmp), plot=Path(plot))
    with pl.Config(tbl_rows=-1, tbl_cols=-1, float_precision=5, tbl_width_chars=250, fmt_str_lengths=40):
        click.echo(result["table"])
    click.echo(result["note"])
    click.echo(f"wrote {plot}")
