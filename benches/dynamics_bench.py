"""Benchmark (not a test) of the pantograph–catenary dynamics against the issue 9 targets.

For each target (EN 50318:2002 at 300 km/h and EN 50318:2018 at 320 km/h in the default 3-D model,
and the 2002 case with ``vertical_plane = true``) it prints the simulated seconds per wall second,
the ratio to the target, DOFs, steps and residual checks per step, and the runs per core-hour of
the 2018 case; the geometrically exact cable elements (``linearised_cables = false``) run as the
baseline in the same process. One thread (RAYON_NUM_THREADS=1); ``--repeat`` runs every case
several times and prints the range (the development machine is shared: the best figure is the
quietest, the range shows the noise).

    python benches/dynamics_bench.py [--repeat 3] [--skip-exact]
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("RAYON_NUM_THREADS", "1")

import pcspark  # noqa: E402

EXACT = {"simulation": {"linearised_cables": False}}
LINEAR = {"simulation": {"linearised_cables": True}}
PLANE = {"simulation": {"vertical_plane": True}}

#: (label, example, speed km/h, overrides, target in simulated s per wall s or None).
CASES = [
    ("2002 @ 300, 3-D default", "en50318_2002", 300.0, None, 1.0),
    ("2018 @ 320, 3-D default", "en50318_2018", 320.0, None, 0.8),
    ("2002 @ 300, vertical_plane", "en50318_2002", 300.0, PLANE, 5.0),
    ("2002 @ 300, 3-D linearised cables", "en50318_2002", 300.0, LINEAR, None),
    ("2002 @ 300, 3-D exact cables", "en50318_2002", 300.0, EXACT, None),
    ("2018 @ 320, 3-D exact cables", "en50318_2018", 320.0, EXACT, None),
]


def run_case(name: str, speed_kmh: float, overrides) -> tuple[float, dict, int, float]:
    t0 = time.perf_counter()
    res = pcspark.simulate(name, speed_kmh, overrides=overrides)
    wall = time.perf_counter() - t0
    steps = res.steps.height - 1
    return wall, res.info, steps, float(res.steps["iterations"][1:].mean())


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=1, help="runs per case (range printed)")
    ap.add_argument("--skip-exact", action="store_true", help="leave out the exact-cable baselines")
    args = ap.parse_args()
    print(f"one core, {args.repeat} run(s) per case; ratio = simulated s / wall s (wall includes building the model)")
    print(f"{'case':36s} {'DOFs':>6s} {'steps':>6s} {'it/step':>7s} {'wall (s)':>13s} {'× real time':>13s} {'× target':>11s}")
    best_2018 = {}
    for label, name, v, overrides, target in CASES:
        if args.skip_exact and overrides is EXACT:
            continue
        walls = []
        for _ in range(args.repeat):
            wall, info, steps, its = run_case(name, v, overrides)
            walls.append(wall)
        lo, hi = min(walls), max(walls)
        sim = info["simulated_s"]
        ratio = f"{sim / hi:.2f}–{sim / lo:.2f}" if args.repeat > 1 else f"{sim / lo:.2f}"
        tgt = ""
        if target is not None:
            tgt = f"{sim / hi / target:.2f}–{sim / lo / target:.2f}" if args.repeat > 1 else f"{sim / lo / target:.2f}"
        wall_s = f"{lo:.2f}–{hi:.2f}" if args.repeat > 1 else f"{lo:.2f}"
        print(f"{label:36s} {info['dofs']:6d} {steps:6d} {its:7.2f} {wall_s:>13s} {ratio:>13s} {tgt:>11s}")
        if name == "en50318_2018":
            best_2018[label] = lo
    for label, wall in best_2018.items():
        print(f"runs per core-hour of the 2018 case ({label}): {3600.0 / wall:.0f}")


if __name__ == "__main__":
    main()
