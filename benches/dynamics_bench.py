"""Benchmark (not a test) of the pantograph–catenary dynamics against its real-time targets
(target: ≥ 1× real time for 2002 @ 300 km/h, ≥ 0.8× for 2018 @ 320 km/h, ≥ 10× in the vertical plane).

For each target (EN 50318:2002 at 300 km/h and EN 50318:2018 at 320 km/h in the default 3-D model,
and the 2002 case with ``vertical_plane = true``) it prints the simulated seconds per wall second,
the ratio to the target, DOFs, steps and residual checks per step, and the runs per core-hour of
the 2018 case; the options (``stepping = "converged"``, the reference;
``linearised_cables = true``; the default is the geometrically exact element in one-pass
stepping) and the default in the paper's strongest wind W6 (no target) run beside the default in
the same process. One thread (RAYON_NUM_THREADS=1); ``--repeat`` runs every case
several times and prints the range (the development machine is shared: the best figure is the
quietest, the range shows the noise).

    python benches/dynamics_bench.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("RAYON_NUM_THREADS", "1")

import pcspark  # noqa: E402
from pcspark.wind import wind_overrides  # noqa: E402

LINEAR = {"simulation": {"linearised_cables": True}}
PLANE = {"simulation": {"vertical_plane": True}}
CONVERGED = {"simulation": {"stepping": "converged"}}

#: (label, example, speed km/h, overrides, target in simulated s per wall s). The default rows
#: (geometrically exact cables) are the baseline the options are compared with in this process.
CASES = [
    ("2002 @ 300, 3-D default (exact)", "en50318_2002", 300.0, None, 1.0),
    ("2018 @ 320, 3-D default (exact)", "en50318_2018", 320.0, None, 0.8),
    ("2002 @ 300, vertical_plane", "en50318_2002", 300.0, PLANE, 10.0),
    ("2002 @ 300, 3-D converged stepping", "en50318_2002", 300.0, CONVERGED, 1.0),
    ("2018 @ 320, 3-D converged stepping", "en50318_2018", 320.0, CONVERGED, 0.8),
    ("2002 @ 300, 3-D linearised cables", "en50318_2002", 300.0, LINEAR, 1.0),
    ("2018 @ 320, 3-D linearised cables", "en50318_2018", 320.0, LINEAR, 0.8),
    ("2002 @ 300, 3-D default in W6", "en50318_2002", 300.0, wind_overrides("W6", seed=1), None),
]


def run_case(name: str, speed_kmh: float, overrides) -> tuple[float, float, dict, int, float]:
    t0, c0 = time.perf_counter(), time.process_time()
    res = pcspark.simulate(name, speed_kmh, overrides=overrides)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    steps = res.steps.height - 1
    return wall, cpu, res.info, steps, float(res.steps["iterations"][1:].mean())


def span(values: list[float], fmt: str = "{:.2f}") -> str:
    lo, hi = min(values), max(values)
    return fmt.format(lo) if len(values) == 1 else f"{fmt.format(lo)}–{fmt.format(hi)}"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=1, help="runs per case (range printed)")
    ap.add_argument("--case", default="", help="only the cases whose label contains this text")
    args = ap.parse_args()
    print(f"one core, {args.repeat} run(s) per case; ratio = simulated s / wall s (wall includes building the model);")
    print("CPU: the same with the process's CPU time (on a shared machine, closer to a quiet core's wall time)")
    print(f"{'case':36s} {'DOFs':>6s} {'steps':>6s} {'it/step':>7s} {'wall (s)':>12s} {'× real time':>12s} {'× target':>11s} {'CPU (s)':>12s} {'CPU × real':>11s} {'CPU × tgt':>10s}")
    best_2018, best = {}, {}
    for label, name, v, overrides, target in (c for c in CASES if args.case in c[0]):
        walls, cpus = [], []
        for _ in range(args.repeat):
            wall, cpu, info, steps, its = run_case(name, v, overrides)
            walls.append(wall)
            cpus.append(cpu)
        sim = info["simulated_s"]
        ratio = [sim / w for w in walls]
        cpu_ratio = [sim / c for c in cpus]
        tgt = span([r / target for r in ratio]) if target else ""
        cpu_tgt = span([r / target for r in cpu_ratio]) if target else ""
        print(
            f"{label:36s} {info['dofs']:6d} {steps:6d} {its:7.2f} {span(walls):>12s} {span(ratio):>12s} {tgt:>11s} "
            f"{span(cpus):>12s} {span(cpu_ratio):>11s} {cpu_tgt:>10s}"
        )
        best[label] = min(walls)
        if name == "en50318_2018":
            best_2018[label] = (min(walls), min(cpus))
    for year in ("2002 @ 300", "2018 @ 320"):
        labels = (f"{year}, 3-D default (exact)", f"{year}, 3-D converged stepping")
        if not all(k in best for k in labels):
            continue
        default, converged = (best[k] for k in labels)
        print(f"{year}: default (one-pass) is {converged / default:.2f}× faster than the converged stepping")
    for label, (wall, cpu) in best_2018.items():
        print(f"runs per core-hour of the 2018 case ({label}): {3600.0 / wall:.0f} (wall), {3600.0 / cpu:.0f} (CPU)")


if __name__ == "__main__":
    main()
