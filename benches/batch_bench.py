"""Benchmark (not a test) of batched dynamics runs (target: batched wall time ≤ 0.5× one by one for
8 runs of EN 50318:2018 at 320 km/h that differ in irregularity amplitude, i.e. ≥ 900 runs per
core-hour, aim 1 500).

For each case (the 2018 case at 320 km/h, default 3-D model, and the 2002 case at 300 km/h with
``vertical_plane = true``) it runs the same 8 entries one by one with :func:`pcspark.simulate` and
together with :func:`pcspark.simulate_many`, alternately in one process, one thread
(RAYON_NUM_THREADS=1), and prints the wall and CPU times, their ratio and the runs per core-hour
of both, and checks that every batched result equals its single run. ``--repeat`` alternates
several times and prints the range (the development machine is shared: the best figure is the
quietest, the range shows the noise).

    python benches/batch_bench.py [--repeat 2] [--runs 8] [--case vertical]
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("RAYON_NUM_THREADS", "1")

import pcspark  # noqa: E402

#: Irregularity wavelength of the entries, m (a quarter of the 2018 span; the amplitudes vary).
WAVELENGTH_M = 12.0

#: (label, example, speed km/h, base overrides).
CASES = [
    ("2018 @ 320, 3-D default", "en50318_2018", 320.0, {}),
    ("2002 @ 300, vertical_plane", "en50318_2002", 300.0, {"simulation": {"vertical_plane": True}}),
]


def entries(base: dict, runs: int) -> list[dict]:
    """`runs` overrides that differ in irregularity amplitude (0 to 3.5 mm by 0.5 mm)."""
    return [{**base, "irregularity": {"amplitude_m": 5e-4 * k, "wavelength_m": WAVELENGTH_M}} for k in range(runs)]


def timed(f):
    t0, c0 = time.perf_counter(), time.process_time()
    out = f()
    return out, time.perf_counter() - t0, time.process_time() - c0


def same(a: pcspark.DynamicsResult, b: pcspark.DynamicsResult) -> bool:
    frames = ("contact", "supports", "droppers", "steps")
    return all(getattr(a, f).equals(getattr(b, f)) for f in frames) and a.stats == b.stats


def span(values: list[float], fmt: str = "{:.2f}") -> str:
    lo, hi = min(values), max(values)
    return fmt.format(lo) if len(values) == 1 else f"{fmt.format(lo)}–{fmt.format(hi)}"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=1, help="alternations per case (range printed)")
    ap.add_argument("--runs", type=int, default=8, help="entries per batch")
    ap.add_argument("--case", default="", help="only the cases whose label contains this text")
    args = ap.parse_args()
    print(f"one core, {args.runs} runs per batch, {args.repeat} alternation(s); times include building the models")
    print(f"{'case':28s} {'one by one (s)':>15s} {'batched (s)':>12s} {'wall ratio':>11s} {'CPU ratio':>10s} "
          f"{'runs/core-h single':>19s} {'runs/core-h batched':>20s} {'equal':>6s}")
    for label, name, v, base in (c for c in CASES if args.case in c[0]):
        ov = entries(base, args.runs)
        walls, cpus, equal = {"single": [], "batch": []}, {"single": [], "batch": []}, True
        for _ in range(args.repeat):
            singles, w, c = timed(lambda: [pcspark.simulate(name, v, overrides=o) for o in ov])
            walls["single"].append(w)
            cpus["single"].append(c)
            batched, w, c = timed(lambda: pcspark.simulate_many(name, v, ov))
            walls["batch"].append(w)
            cpus["batch"].append(c)
            equal = equal and all(same(a, b) for a, b in zip(batched, singles))
        ratio = [b / s for b, s in zip(walls["batch"], walls["single"])]
        cpu_ratio = [b / s for b, s in zip(cpus["batch"], cpus["single"])]
        per_hour = {k: [3600.0 * args.runs / t for t in cpus[k]] for k in cpus}
        print(
            f"{label:28s} {span(walls['single']):>15s} {span(walls['batch']):>12s} {span(ratio):>11s} "
            f"{span(cpu_ratio):>10s} {span(per_hour['single'], '{:.0f}'):>19s} "
            f"{span(per_hour['batch'], '{:.0f}'):>20s} {str(equal):>6s}"
        )
    print("runs per core-hour from the CPU time (on a shared machine, closer to a quiet core's wall time)")


if __name__ == "__main__":
    main()
