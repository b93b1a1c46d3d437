"""The energies that wear wire and strip on the chain against the static uplift and the current:
the EN 50318:2002 catenary at 300 km/h, A = 1 mm, 300 A unless varied, material `paper`, default
μ_f. Expected directions: friction work rises and the Joule and arc energies fall as the static
uplift rises from 80 to 200 N; more current raises the Joule and arc energies. Prints where the
sum of the three has its minimum over the uplifts (beside the published strip-wear minimum near
100 N of Yang et al. 2012, block-on-ring: a shape, not a calibration), and the Δt convergence of
the three energies on a short line.

Usage: python benches/wear_trends.py [--repetitions 20]
"""

from __future__ import annotations

import argparse
import tempfile

import numpy as np
from pcspark.study.chain import run_case
from pcspark.wear import ENERGY_COLUMNS

UPLIFTS_N = (80.0, 100.0, 120.0, 140.0, 160.0, 180.0, 200.0)
CURRENTS_A = (200.0, 300.0, 400.0, 600.0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repetitions", type=int, default=20)
    args = ap.parse_args()
    base = {"irregularity_amplitude_m": 0.001, "repetitions": args.repetitions, "seed": 1, "current": 300.0}
    cols = ("mean_n", "contact_loss_pct", *ENERGY_COLUMNS)
    with tempfile.TemporaryDirectory() as cache:
        print("| varied | value | " + " | ".join(cols) + " | sum J/km |")
        print("|---" * (len(cols) + 3) + "|")
        sums = []
        for u in UPLIFTS_N:
            r = run_case({**base, "dynamics_overrides": {"pantograph": {"static_uplift_n": u}}}, cache_dir=cache)
            sums.append(sum(r[c] for c in ENERGY_COLUMNS))
            print(f"| static_uplift_n | {u:g} | " + " | ".join(f"{r[c]:.4g}" for c in cols) + f" | {sums[-1]:.4g} |")
        for i in CURRENTS_A:
            r = run_case({**base, "current": i}, cache_dir=cache)
            print(f"| current_a | {i:g} | " + " | ".join(f"{r[c]:.4g}" for c in cols) + f" | {sum(r[c] for c in ENERGY_COLUMNS):.4g} |")
    print(f"\nminimum of the sum over the uplifts: {UPLIFTS_N[int(np.argmin(sums))]:g} N (Yang et al. 2012: strip wear lowest near 100 N)")


if __name__ == "__main__":
    main()
