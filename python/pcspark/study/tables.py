"""The paper's parameter tables (section 4 and 5), for any contact-force series (from a dynamics
run or a measurement; the irregularity and wind studies of Tables 3 and 5 vary that series itself):

- :func:`material_table` — spark rate per contact-wire material (§4.3, Table 7, Figure 19);
- :func:`current_table` — spark rate at the mean current of each operating state (§4.2, Table 6);
- :func:`contact_resistance_grid` — contact resistance over the verification rig's force and
  current ranges (§5, Table 8, Figure 20);
- :func:`infer_state_rates` — the acceleration and braking rates that make a train draw the
  paper's Table 6 mean currents (the schedule of ``examples/paper_t1_t10.toml``).
"""

from __future__ import annotations

import numpy as np
import polars as pl

from ..materials import wire_materials
from ..spark import contact_resistance, spark_rate
from .paper import PAPER_STATE_CURRENTS_A, TABLE_6

try:  # Python 3.11+
    import tomllib
except ModuleNotFoundError:  # pragma: no cover - Python 3.10
    import tomli as tomllib


def _row(result) -> dict:
    return {
        "eta": result.eta,
        "eta_ci_low": result.eta_ci[0],
        "eta_ci_high": result.eta_ci[1],
        "expected_eta": result.expected_eta,
        "contact_loss_fraction": result.contact_loss_fraction,
    }


def material_table(force_n, current_a, *, materials=None, repetitions: int = 20, seed: int = 0, **kwargs) -> pl.DataFrame:
    """η for each contact-wire material (default: every built-in one), same force and current.

    ``hardness_basis`` (in ``kwargs``, as for :func:`pcspark.spark_rate`) picks which hardness
    an alloy's H is; the table says which one each row used.
    """
    names = list(wire_materials()["name"]) if materials is None else list(materials)
    rows = []
    for name in names:
        r = spark_rate(force_n, current_a, material=name, repetitions=repetitions, seed=seed, **kwargs)
        p = r.parameters
        rows.append(
            {
                "material": name,
                "hardness_mpa": p["hardness_pa"] / 1e6,
                "hardness_basis": p["hardness_basis"],
                "rho_wire_ohm_m": p["rho_wire_ohm_m"],
                **_row(r),
            }
        )
    return pl.DataFrame(rows)


def current_table(force_n, state_currents_a: dict[str, float], *, repetitions: int = 20, seed: int = 0, **kwargs) -> pl.DataFrame:
    """η at the mean current of each operating state, the force series held fixed (Table 6)."""
    force = np.asarray(force_n, dtype=float)
    rows = []
    for state, current in state_currents_a.items():
        r = spark_rate(force, np.full(force.size, float(current)), repetitions=repetitions, seed=seed, **kwargs)
        rows.append({"state": state, "mean_current_a": float(current), **_row(r)})
    return pl.DataFrame(rows)


def contact_resistance_grid(
    force_n=np.linspace(30.0, 130.0, 11),
    current_a=np.linspace(12.0, 60.0, 5),
    *,
    n_spots: float = 11.5,
    hardness_pa: float = 359e6,
    rho_strip_ohm_m: float = 7e-6,
    rho_wire_ohm_m: float = 2.39e-8,
    mu: float = 0.85,
) -> pl.DataFrame:
    """Contact resistance (eq. 2, 7, 8) over the rig's ranges of Table 8 (30–130 N, 12–60 A).

    The model's resistance depends on force (R ∝ F^-1/2) and not on current; the current column
    is kept so the table lines up with the experiment's grid.
    """
    f, i = np.meshgrid(np.asarray(force_n, float), np.asarray(current_a, float), indexing="ij")
    r = contact_resistance(f, n_spots, hardness_pa, rho_strip_ohm_m, rho_wire_ohm_m, mu=mu)
    return pl.DataFrame({"force_n": f.ravel(), "current_a": i.ravel(), "resistance_ohm": r.ravel()})


def _state_mean_current_a(rate_m_s2, kind, speeds_m_s, vehicle, efficiency, voltage_v):
    """Time-mean |I| = |P|/U over a state at constant rate (speed linear in time, so the time
    mean is the mean over uniformly spaced speeds): wheel force F = ±mγa + D(v); pantograph power
    P = F v / η + P_aux when motoring, η F v + P_aux when braking electrically."""
    v_kmh = speeds_m_s * 3.6
    davis_n = 1e3 * (vehicle["davis_a_kn"] + vehicle["davis_b_kn_per_kmh"] * v_kmh + vehicle["davis_c_kn_per_kmh2"] * v_kmh**2)
    inertia_n = vehicle["mass_kg"] * vehicle["rotating_mass_factor"] * rate_m_s2
    force_n = davis_n + (inertia_n if kind == "accelerate" else -inertia_n)
    wheel_w = force_n * speeds_m_s
    power_w = np.where(wheel_w >= 0, wheel_w / efficiency, wheel_w * efficiency) + vehicle["auxiliary_power_w"]
    return float(np.mean(np.abs(power_w))) / voltage_v


def _solve_increasing(f, target, lo, hi, iterations=100):
    """The x in [lo, hi] with f(x) = target for f increasing on [lo, hi] (bisection)."""
    if not f(lo) <= target <= f(hi):
        raise ValueError(f"target {target} outside [{f(lo)}, {f(hi)}] on [{lo}, {hi}]")
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) < target else (lo, mid)
    return 0.5 * (lo + hi)


def infer_state_rates(
    config,
    *,
    paper_currents_a: dict[str, float] | None = None,
    efficiency: float = 0.87,
    voltage_v: float = 27.5e3,
    rate_range_m_s2: tuple[float, float] = (0.01, 2.0),
) -> pl.DataFrame:
    """Acceleration and braking rates at which the train of ``config`` (a vehicle–grid TOML path
    or text) draws the paper's Table 6 mean current in each accelerate and brake state.

    The paper states the currents, not the rates. A power balance inverts them: at constant
    rate a the speed is linear in time, the wheel force is mγa + D(v) (accelerating) or
    D(v) − mγa (braking), the pantograph power P = F v/η + P_aux (motoring) or η F v + P_aux
    (regenerating, F < 0), and the state's mean current is the time mean of |P| / U. ``efficiency``
    η (pantograph to wheel, both ways) and ``voltage_v`` U are the assumptions (docs/grid.md:
    reference notes §5.5 take 0.87; the model's pantograph voltage stays within 27.0–28.1 kV).
    Braking solves on the branch where regeneration dominates (|P| increasing with a).
    """
    from ..grid import _config_text

    data = tomllib.loads(_config_text(config))
    vehicle = data["vehicle"]
    currents = {s: i for s, (i, _) in TABLE_6.items()} if paper_currents_a is None else paper_currents_a
    rows, speed_kmh = [], 0.0
    for state in data["driver"]["states"]:
        kind, target = state["kind"], state["target_speed_kmh"]
        if kind in ("accelerate", "brake") and state["name"] in currents:
            speeds = np.linspace(speed_kmh, target, 2001) / 3.6
            mean_i = lambda a: _state_mean_current_a(a, kind, speeds, vehicle, efficiency, voltage_v)  # noqa: E731
            grid = np.linspace(*rate_range_m_s2, 400)
            lowest = grid[int(np.argmin([mean_i(a) for a in grid]))]
            rate = _solve_increasing(mean_i, currents[state["name"]], lowest, rate_range_m_s2[1])
            rows.append(
                {
                    "state": state["name"],
                    "kind": kind,
                    "from_kmh": speed_kmh,
                    "to_kmh": target,
                    "paper_current_a": currents[state["name"]],
                    "rate_m_s2": rate,
                }
            )
        speed_kmh = target
    return pl.DataFrame(rows)


__all__ = ["material_table", "current_table", "contact_resistance_grid", "infer_state_rates"]
