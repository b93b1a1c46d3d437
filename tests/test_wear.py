"""The energies that wear wire and strip, from Python: closed forms, the arc table's energy, Δt
convergence on a dynamics run, the fit's recovery and refusals, the wear law, the line map and
the chain's trends (the core's own checks are in crates/pcspark-core/src/wear)."""

import numpy as np
import pcspark
import polars as pl
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pcspark import wear
from pcspark.errors import ParameterError, ShapeError
from pcspark.linemap import line_map

DT = 5e-4
SPEED_KMH = 300.0


def _constant(force_n, current_a, k=400, **kwargs):
    return pcspark.spark_rate(np.full(k, force_n), np.full(k, current_a), **kwargs)


def test_friction_is_mu_f_v_t_and_joule_i_squared_r_t_at_constant_force_and_current():
    # n fixed at 11 spots and a force at which none boils: no arc, W_J = I² R_c T over whole periods.
    f, i, mu_f = 2000.0, 300.0, 0.3
    spark = _constant(f, i, spots=pcspark.SpotCounts(mean=11.0, std=1e-9, minimum=11, maximum=11), repetitions=3)
    e = wear.energies(spark, dt_s=DT, speed_kmh=SPEED_KMH, friction_coefficient=mu_f)
    t = 400 * DT
    p = spark.parameters
    r_c = float(pcspark.contact_resistance(f, 11.0, p["hardness_pa"], p["rho_strip_ohm_m"], p["rho_wire_ohm_m"]))
    assert e["arc_j"][0] == 0.0
    assert e["friction_j"][0] == pytest.approx(mu_f * f * SPEED_KMH / 3.6 * t, rel=1e-9)
    assert e["joule_j"][0] == pytest.approx(i * i * r_c * t, rel=1e-9)
    km = SPEED_KMH / 3.6 * t / 1e3
    assert e["friction_j_per_km"][0] == pytest.approx(e["friction_j"][0] / km, rel=1e-12)


@pytest.fixture(scope="module")
def run():
    r = pcspark.simulate("en50318_2018", SPEED_KMH, overrides={"catenary": {"spans": 6}, "simulation": {"element_length_m": 1.0, "dt_s": 1e-3, "evaluation_first_span": 2, "evaluation_spans": 2}})
    c = r.contact_total.filter(pl.col("pantograph") == 0)
    spark = pcspark.spark_rate(c["force_n"].to_numpy(), np.full(c.height, 600.0), repetitions=20, seed=1)
    kw = {"dt_s": r.info["dt_s"], "speed_kmh": SPEED_KMH, "gap_m": c["gap_m"].to_numpy(), "position_m": c["x_m"].to_numpy()}
    arcs = spark.arcs(**kw)
    return r, spark, arcs, kw


def test_the_arc_energy_is_the_arc_tables_and_the_bins_add_up(run):
    _, spark, arcs, kw = run
    whole = wear.energies(spark, arcs, **kw, bin_m=None)
    binned = wear.energies(spark, arcs, **kw, bin_m=5.0)
    total = arcs.events["energy_j"].sum() / arcs.repetitions
    assert total > 0.0
    assert whole["arc_j"][0] == pytest.approx(total, rel=1e-12)
    assert whole["arc_j_per_km"][0] == pytest.approx(arcs.summary["arc_energy_j_per_km"], rel=1e-9)
    for c in ("friction_j", "joule_j", "arc_j", "distance_km"):
        assert binned[c].sum() == pytest.approx(whole[c][0], rel=1e-12), c
    # Running the arcs here gives the same as giving them.
    assert wear.energies(spark, **kw, bin_m=None).equals(whole)


def test_the_line_map_carries_the_energies_per_bin(run):
    r, spark, arcs, kw = run
    coefficients = {"k_friction": 1e-9, "k_joule": 2e-8, "k_arc": 3e-8}
    m = line_map(r, spark, arcs, bin_m=5.0, wear={"wire": coefficients})
    direct = wear.energies(spark, arcs, **kw, bin_m=5.0)
    for c in ("friction_j", "joule_j", "arc_j", "friction_j_per_km", "joule_j_per_km", "arc_j_per_km"):
        np.testing.assert_allclose(m.bins[c].to_numpy(), direct[c].to_numpy(), rtol=1e-12, err_msg=c)
    worst = m.worst(3, by="wire_wear_mm2_per_100k_passes")
    assert worst["wire_wear_mm2_per_100k_passes"][0] == m.bins.filter(pl.col("in_window"))["wire_wear_mm2_per_100k_passes"].max()
    limited = line_map(r, spark, arcs, bin_m=5.0, wear={"wire": coefficients, "section_mm2": 120.0, "limit_mm2": 96.0})
    worn = limited.bins.filter(pl.col("wire_wear_mm2_per_100k_passes") > 0.0)
    assert limited.bins["passes_until_limit"].null_count() == limited.bins.height - worn.height
    np.testing.assert_allclose(worn["passes_until_limit"].to_numpy(), 24.0 / (worn["wire_wear_mm2_per_100k_passes"].to_numpy() / 1e5), rtol=1e-12)
    with pytest.raises(ParameterError, match="together"):
        line_map(r, spark, arcs, bin_m=5.0, wear={"section_mm2": 120.0, "limit_mm2": 96.0})
    with pytest.raises(ParameterError, match="unknown option"):
        line_map(r, spark, arcs, bin_m=5.0, wear={"frictoin_coefficient": 0.3})
    with pytest.raises(ParameterError, match="needs the arcs"):
        line_map(r, spark, bin_m=5.0, wear={})


def test_energies_converge_in_the_dynamics_step():
    """0.5 ms within 10 % of 0.25 ms for each of the three energies per km (20 repetitions)."""
    per_km = {}
    for dt in (5e-4, 2.5e-4):
        r = pcspark.simulate("en50318_2018", SPEED_KMH, overrides={"catenary": {"spans": 6}, "simulation": {"element_length_m": 1.0, "dt_s": dt, "evaluation_first_span": 2, "evaluation_spans": 2}})
        c = r.contact_total.filter(pl.col("pantograph") == 0)
        spark = pcspark.spark_rate(c["force_n"].to_numpy(), np.full(c.height, 600.0), repetitions=20, seed=1)
        e = wear.energies(spark, dt_s=dt, speed_kmh=SPEED_KMH, gap_m=c["gap_m"].to_numpy(), position_m=c["x_m"].to_numpy(), bin_m=None)
        per_km[dt] = e.select(wear.ENERGY_COLUMNS).row(0)
    for name, a, b in zip(wear.ENERGY_COLUMNS, per_km[5e-4], per_km[2.5e-4]):
        assert b > 0.0, name
        assert abs(a - b) <= 0.10 * b, f"{name}: {a} at 0.5 ms vs {b} at 0.25 ms"


def _synthetic(rows=40, seed=3):
    g = np.random.default_rng(seed)
    table = pl.DataFrame({"friction_j_per_km": g.uniform(1e4, 4e4, rows), "joule_j_per_km": g.uniform(5e2, 5e3, rows), "arc_j_per_km": g.uniform(0.0, 2e4, rows)})
    k = np.array([2e-9, 3e-8, 1.5e-8])
    clean = table.to_numpy() @ k
    return table, k, clean * (1.0 + 0.01 * g.standard_normal(rows))


def test_the_fit_recovers_known_coefficients_from_noisy_wear():
    table, k, measured = _synthetic()
    f = wear.fit(table, measured)
    got = np.array([f.k_friction, f.k_joule, f.k_arc])
    assert np.all(np.abs(got - k) <= 0.05 * k), (got, k)
    se = np.array([f.se_friction, f.se_joule, f.se_arc])
    assert np.all(se > 0.0) and np.all(np.abs(got - k) <= 4.0 * se), (got, k, se)
    assert f.rows == 40 and f.at_bound == () and 0.0 < f.residual_rms < 0.02 * measured.mean()


def test_the_fit_refuses_ill_posed_problems():
    table, _, measured = _synthetic()
    with pytest.raises(ParameterError, match="at least 4"):
        wear.fit(table.head(3), measured[:3])
    with pytest.raises(ParameterError, match="collinear"):
        wear.fit(table.with_columns(joule_j_per_km=pl.col("friction_j_per_km") * 0.1), measured)
    with pytest.raises(ParameterError, match="arc_j_per_km is 0 in every row"):
        wear.fit(table.with_columns(arc_j_per_km=pl.lit(0.0)), measured)
    with pytest.raises(ParameterError, match=r"joule_j_per_km\[0\]"):
        wear.fit(table.with_columns(joule_j_per_km=pl.when(pl.int_range(pl.len()) == 0).then(float("nan")).otherwise(pl.col("joule_j_per_km"))), measured)
    with pytest.raises(ParameterError, match=r"measured\[1\]"):
        wear.fit(table, np.r_[measured[:1], np.inf, measured[2:]])
    with pytest.raises(ShapeError, match="40 rows"):
        wear.fit(table, measured[:-1])


def test_the_wear_law_and_the_passes_until_the_section_limit():
    table = pl.DataFrame({"friction_j_per_km": [2e4], "joule_j_per_km": [1e3], "arc_j_per_km": [4e3]})
    wire = {"k_friction": 1e-9, "k_joule": 1e-8, "k_arc": 2e-8}
    strip = wear.WearCoefficients(2e-9, 3e-8, 4e-8)
    out = wear.wear_rates(table, wire=wire, strip=strip, arc_wire_fraction=0.25)
    per_pass = (1e-9 * 2e4 + 1e-8 * 1e3 + 2e-8 * 0.25 * 4e3) / 1e3
    assert out["wire_wear_mm2_per_100k_passes"][0] == pytest.approx(1e5 * per_pass, rel=1e-12)
    assert out["strip_wear_mm_per_10k_km"][0] == pytest.approx(1e4 * (2e-9 * 2e4 + 3e-8 * 1e3 + 4e-8 * 0.75 * 4e3), rel=1e-12)
    assert wear.wear_rates(table).columns == table.columns
    passes = wear.passes_until([1.0, 2.0], section_mm2=120.0, limit_mm2=96.0)
    np.testing.assert_allclose(passes, [24.0 / 1e-5, 12.0 / 1e-5], rtol=1e-12)
    with pytest.raises(ParameterError, match=r"wire_wear_mm2_per_100k_passes\[1\] = 0.0"):
        wear.passes_until([1.0, 0.0], section_mm2=120.0, limit_mm2=96.0)
    with pytest.raises(ParameterError, match="limit_mm2"):
        wear.passes_until(1.0, section_mm2=120.0, limit_mm2=130.0)
    with pytest.raises(ParameterError, match="k_arc"):
        wear.wear_rates(table, wire={**wire, "k_arc": -1.0})
    with pytest.raises(ParameterError, match="arc_wire_fraction"):
        wear.wear_rates(table, wire=wire, arc_wire_fraction=1.5)


def test_bad_arguments_name_themselves():
    spark = _constant(100.0, 300.0)
    with pytest.raises(ParameterError, match="friction_coefficient"):
        wear.energies(spark, dt_s=DT, speed_kmh=SPEED_KMH, friction_coefficient=-0.1)
    with pytest.raises(ParameterError, match="speed_kmh"):
        wear.energies(spark, dt_s=DT, speed_kmh=0.0)
    other = _constant(100.0, 300.0, repetitions=2).arcs(dt_s=DT, speed_kmh=SPEED_KMH)
    with pytest.raises(ShapeError, match="repetitions"):
        wear.energies(spark, other, dt_s=DT, speed_kmh=SPEED_KMH)
    with pytest.raises(ParameterError, match="bin_m"):
        wear.energies(spark, dt_s=DT, speed_kmh=SPEED_KMH, position_m=np.arange(400.0), bin_m=0.0)


def test_the_chain_reports_energies_and_with_coefficients_wear(tmp_path):
    from pcspark.study.chain import run_case

    short = {"catenary": {"spans": 5}, "simulation": {"vertical_plane": True, "dt_s": 0.002, "element_length_m": 1.0, "evaluation_first_span": 2, "evaluation_spans": 1}}
    base = {"dynamics_overrides": short, "repetitions": 3, "seed": 2, "irregularity_amplitude_m": 0.001}
    row = run_case(base, cache_dir=tmp_path)
    assert row["arc_j_per_km"] == pytest.approx(row["arc_energy_j_per_km"], rel=1e-9)
    assert row["friction_j_per_km"] > 0.0 and row["joule_j_per_km"] > 0.0
    assert "wire_wear_mm2_per_100k_passes" not in row
    k = {"k_friction": 1e-9, "k_joule": 1e-8, "k_arc": 1e-8}
    worn = run_case({**base, "wire_wear": k, "strip_wear": k, "arc_wire_fraction": 1.0}, cache_dir=tmp_path)
    wire = 1e5 * (1e-9 * row["friction_j_per_km"] + 1e-8 * (row["joule_j_per_km"] + row["arc_j_per_km"])) / 1e3
    assert worn["wire_wear_mm2_per_100k_passes"] == pytest.approx(wire, rel=1e-9)
    assert worn["strip_wear_mm_per_10k_km"] == pytest.approx(1e4 * (1e-9 * row["friction_j_per_km"] + 1e-8 * row["joule_j_per_km"]), rel=1e-9)
    from pcspark.errors import ConfigError

    with pytest.raises(ConfigError, match="wire_wear"):
        run_case({**base, "wire_wear": {"k_friction": 1.0}}, cache_dir=tmp_path)


def test_trends_on_the_chain(tmp_path):
    """EN 50318:2002 case at 300 km/h (A = 1 mm, default numerics): as the static uplift rises
    from 80 to 200 N at 300 A, friction work rises and the Joule and arc energies fall; more
    current raises the Joule and arc energies. Directions only, nothing tuned
    (benches/wear_trends.py prints the table and the minimum of the sum)."""
    from pcspark.study.chain import run_case

    base = {"irregularity_amplitude_m": 0.001, "repetitions": 20, "seed": 1, "current": 300.0}
    row = lambda **kw: run_case({**base, **kw}, cache_dir=tmp_path)
    uplift = lambda u: {"dynamics_overrides": {"pantograph": {"static_uplift_n": u}}}
    rows = [row(**uplift(u)) for u in (80.0, 140.0, 200.0)]
    cols = {c: np.array([r[c] for r in rows]) for c in wear.ENERGY_COLUMNS}
    assert np.all(np.diff(cols["friction_j_per_km"]) > 0), cols
    assert np.all(np.diff(cols["joule_j_per_km"]) < 0), cols
    assert np.all(np.diff(cols["arc_j_per_km"]) < 0), cols
    by_current = [row(current=i) for i in (200.0, 300.0, 400.0)]
    for c in ("joule_j_per_km", "arc_j_per_km"):
        assert np.all(np.diff([r[c] for r in by_current]) > 0), (c, [r[c] for r in by_current])


@settings(max_examples=30, deadline=None)
@given(
    force=st.lists(st.floats(-50.0, 400.0), min_size=2, max_size=60),
    current=st.floats(0.0, 1200.0),
    mu_f=st.floats(0.0, 2.0),
)
def test_energies_are_finite_and_non_negative_for_any_series(force, current, mu_f):
    spark = pcspark.spark_rate(np.array(force), np.full(len(force), current), repetitions=2, seed=5)
    e = wear.energies(spark, dt_s=DT, speed_kmh=SPEED_KMH, friction_coefficient=mu_f)
    values = e.to_numpy()
    assert np.all(np.isfinite(values)) and np.all(values >= 0.0)


@settings(max_examples=30, deadline=None)
@given(rows=st.lists(st.tuples(st.floats(0.0, 1e6), st.floats(0.0, 1e6), st.floats(0.0, 1e6), st.floats(-1e3, 1e3)), min_size=0, max_size=12))
def test_the_fit_either_answers_finite_non_negative_coefficients_or_refuses(rows):
    table = pl.DataFrame({c: [r[i] for r in rows] for i, c in enumerate(wear.ENERGY_COLUMNS)}, schema={c: pl.Float64 for c in wear.ENERGY_COLUMNS})
    try:
        f = wear.fit(table, [r[3] for r in rows])
    except ParameterError:
        return
    values = [f.k_friction, f.k_joule, f.k_arc, f.se_friction, f.se_joule, f.se_arc, f.residual_rms]
    assert all(np.isfinite(values)) and min(values[:3]) >= 0.0


def test_the_wear_map_figure_draws_energies_and_wear(run):
    from pcspark.plot import wear_map_figure

    r, spark, arcs, _ = run
    m = line_map(r, spark, arcs, bin_m=5.0, wear={"wire": {"k_friction": 1e-9, "k_joule": 2e-8, "k_arc": 3e-8}})
    fig = wear_map_figure(m, label="test")
    assert len(fig.axes) == 2 and len(fig.axes[0].patches) == 3 * m.bins.height
    with pytest.raises(ParameterError, match="no wear energies"):
        wear_map_figure(line_map(r, spark, arcs, bin_m=5.0))


def test_through_an_overlap_the_contact_points_energies_add_up():
    from pcspark.linemap import contact_points

    coarse = {"simulation": {"element_length_m": 1.0, "dt_s": 2e-3, "vertical_plane": True, "start_m": 440.0, "end_m": 715.0}}
    r = pcspark.simulate("line_overlap", SPEED_KMH, overrides=coarse)
    points = contact_points(r, 600.0, speed_kmh=SPEED_KMH, repetitions=10, seed=1)
    assert len(points.sparks) == 2
    b = line_map(r, points, bin_m=5.0, wear={}).bins
    # Friction: μ_f v Σ F dt over both wires' forces, to the resampling of the arc step (1 %).
    forces = r.wire_forces(0)
    expected = wear.DEFAULT_FRICTION_COEFFICIENT * SPEED_KMH / 3.6 * r.info["dt_s"] * np.clip(forces, 0.0, None).sum()
    assert b["friction_j"].sum() == pytest.approx(expected, rel=0.01)
    arcs = sum(a.events["energy_j"].sum() / a.repetitions for a in points.arcs)
    assert b["arc_j"].sum() == pytest.approx(arcs, rel=1e-12)
    both = (points.current_a[0] > 0) & (points.current_a[1] > 0)
    assert both.any() and b["joule_j"].sum() > 0.0
