"""Wall-time overhead of wind on a run (issue 7: at most +30 %, field generation included):
the same catenary and speed in calm air and in the paper's W6 (30 m/s, 60°), same process,
alternating, best of --repeat. Not a test: prints the ratio.

    python benches/wind_bench.py [--config en50318_2002] [--speed-kmh 300] [--repeat 2]
"""

from __future__ import annotations

import argparse
import time

import pcspark
from pcspark.wind import wind_overrides


def wall(config: str, speed: float, overrides) -> tuple[float, float]:
    """Wall time of one run (model, field, stepping, tables) and its mean iterations per step."""
    t0 = time.perf_counter()
    r = pcspark.simulate(config, speed, overrides=overrides)
    return time.perf_counter() - t0, float(r.steps["iterations"][1:].mean())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="en50318_2002")
    ap.add_argument("--speed-kmh", type=float, default=300.0)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--condition", default="W6")
    args = ap.parse_args()
    calm, windy = [], []
    for _ in range(args.repeat):
        calm.append(wall(args.config, args.speed_kmh, None))
        windy.append(wall(args.config, args.speed_kmh, wind_overrides(args.condition)))
    (c, ic), (w, iw) = min(calm), min(windy)
    print(f"{args.config} at {args.speed_kmh:g} km/h: calm {c:.2f} s, {args.condition} {w:.2f} s (best of {args.repeat})")
    print(f"calm runs {', '.join(f'{x[0]:.2f}' for x in calm)} s; wind runs {', '.join(f'{x[0]:.2f}' for x in windy)} s")
    print(f"iterations per step: calm {ic:.3f}, wind {iw:.3f} (ratio {iw / ic:.3f})")
    print(f"wind overhead: {100 * (w / c - 1):+.1f} % (target <= +30 %); per iteration {100 * (w / iw / (c / ic) - 1):+.1f} %")


if __name__ == "__main__":
    main()
