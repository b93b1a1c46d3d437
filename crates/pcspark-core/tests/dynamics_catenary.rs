//! Checks of the assembled catenary and of whole runs: dropper lengths and forces against the
//! hand calculation (reference notes §4.6), the static elasticity against an independent linear
//! 2-D solve, the mean contact force against the applied uplift, time-step and mesh convergence,
//! determinism, and the errors raised before any time stepping.

use faer::Mat;
use faer::linalg::solvers::Solve;
use pcspark_core::Error;
use pcspark_core::dynamics::catenary::Catenary;
use pcspark_core::dynamics::config::Stepping;
use pcspark_core::dynamics::filter::low_pass;
use pcspark_core::dynamics::{Config, Model, Run, RunOutput, en50318, statics};

fn data(name: &str) -> String {
    let path = format!(
        "{}/../../python/pcspark/data/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(path).expect("shipped example")
}

fn config(name: &str) -> Config {
    Config::from_toml(&data(name)).expect("valid example")
}

/// The 2018 reference catenary shortened to `spans` spans, window on span 2, element `h`.
fn short_2018(spans: usize, h: f64, dt: f64) -> Config {
    let mut c = config("en50318_2018");
    c.catenary.spans = Some(spans);
    c.simulation.element_length_m = h;
    c.simulation.dt_s = dt;
    c.simulation.evaluation_first_span = 2;
    c.simulation.evaluation_spans = 1;
    c
}

#[test]
fn dropper_lengths_and_forces_match_the_hand_calculation() {
    // §4.6 (bench catenary, g = 9.81): F = 161.6 N for droppers 1 and 9, 51.5 N for 2–8; lengths
    // 1.025, 0.904, 0.818, 0.766, 0.749 m. The hand calculation neglects E·I and the along-span
    // distribution of the wire weight between droppers, hence the 1.5 % / 3 mm tolerance.
    let c = config("en50318_2018");
    let cat = Catenary::build(&c.catenary, c.simulation.element_length_m).unwrap();
    let span: Vec<_> = cat.droppers.iter().filter(|d| d.span == 9).collect();
    let lengths = [
        1.025, 0.904, 0.818, 0.766, 0.749, 0.766, 0.818, 0.904, 1.025,
    ];
    for (d, &l) in span.iter().zip(&lengths) {
        assert!(
            (d.length_m - l).abs() < 3e-3,
            "dropper at {} m: {} vs {l}",
            d.x_m,
            d.length_m
        );
        let f = if l > 1.0 { 161.6 } else { 51.5 };
        assert!(
            (d.force_n / f - 1.0).abs() < 0.015,
            "dropper at {} m: {} N vs {f}",
            d.x_m,
            d.force_n
        );
        assert!(d.unstrained_length_m < d.length_m);
    }
    // Total dropper load per span 683 N (§4.6).
    let total: f64 = span.iter().map(|d| d.force_n).sum();
    assert!((total / 683.0 - 1.0).abs() < 0.01, "total {total}");
    // The shape-found state is an equilibrium of the nonlinear model: out-of-balance force
    // tiny against the 50–160 N dropper forces.
    assert!(
        cat.shape_residual_n < 1e-2,
        "residual {} N",
        cat.shape_residual_n
    );
    // Pre-sag: the contact wire at mid-span is 55 mm below the support level.
    let s = &cat.structure;
    let mid = cat.contact_wires[0]
        .iter()
        .find(|&&n| (s.coords[n][0] - 9.5 * 55.0).abs() < 1e-9)
        .unwrap();
    assert!((s.coords[*mid][2] + 0.055).abs() < 1e-9);
}

/// Independent linear 2-D model of the catenary (vertical DOFs only, dense): strings with
/// tension T, the same finite-difference bending, droppers as springs EA/L₀ (taut), steady-arm
/// and messenger-support springs, wire ends fixed. Returns the uplift at node `load` per 1 N.
fn linear_elasticity(c: &Config, cat: &Catenary, load_x: f64) -> f64 {
    let s = &cat.structure;
    let n = cat.contact_wires[0].len();
    let mut k = Mat::<f64>::zeros(2 * n, 2 * n);
    let x: Vec<f64> = cat.contact_wires[0]
        .iter()
        .map(|&i| s.coords[i][0])
        .collect();
    let mut add = |i: usize, j: usize, v: f64| k[(i, j)] += v;
    for (off, wire) in [
        (0, &c.catenary.contact_wire),
        (n, &c.catenary.messenger_wire),
    ] {
        for e in 0..n - 1 {
            let kt = wire.tension_n / (x[e + 1] - x[e]);
            add(off + e, off + e, kt);
            add(off + e + 1, off + e + 1, kt);
            add(off + e, off + e + 1, -kt);
            add(off + e + 1, off + e, -kt);
        }
        for i in 1..n - 1 {
            let (hl, hr) = (x[i] - x[i - 1], x[i + 1] - x[i]);
            let sc = 2.0 / (hl + hr);
            let coef = [sc / hl, -sc / hl - sc / hr, sc / hr];
            let w = wire.ei_n_m2 * 0.5 * (hl + hr);
            for p in 0..3 {
                for q in 0..3 {
                    add(off + i - 1 + p, off + i - 1 + q, w * coef[p] * coef[q]);
                }
            }
        }
    }
    for d in &cat.droppers {
        let i = x.iter().position(|&xi| (xi - d.x_m).abs() < 1e-9).unwrap();
        let kd = c.catenary.droppers.ea_n / d.unstrained_length_m;
        add(i, i, kd);
        add(n + i, n + i, kd);
        add(i, n + i, -kd);
        add(n + i, i, -kd);
    }
    for sup in &cat.supports {
        let i = x
            .iter()
            .position(|&xi| (xi - sup.x_m).abs() < 1e-9)
            .unwrap();
        add(i, i, c.catenary.steady_arm.stiffness_n_m);
        add(n + i, n + i, c.catenary.messenger_support.stiffness_n_m);
    }
    for end in [0, n - 1, n, 2 * n - 1] {
        for j in 0..2 * n {
            k[(end, j)] = 0.0;
            k[(j, end)] = 0.0;
        }
        k[(end, end)] = 1.0;
    }
    let i = x.iter().position(|&xi| (xi - load_x).abs() < 1e-9).unwrap();
    let mut f = Mat::<f64>::zeros(2 * n, 1);
    f[(i, 0)] = 1.0;
    let u = k.partial_piv_lu().solve(&f);
    u[(i, 0)]
}

#[test]
fn static_elasticity_matches_an_independent_linear_solve() {
    // 5 spans of the 2018 catenary; elasticity at support, first dropper, quarter and mid-span
    // of the central span under 10 N (small: linear range, droppers stay taut).
    let mut c = short_2018(5, 0.5, 1e-3);
    c.catenary.spans = Some(5);
    let cat = Catenary::build(&c.catenary, c.simulation.element_length_m).unwrap();
    let xs = [110.0, 114.5, 126.0, 137.5];
    let e = statics::elasticity_m_n(&cat, &xs, 10.0).unwrap();
    for (x, ei) in xs.iter().zip(&e) {
        let lin = linear_elasticity(&c, &cat, *x);
        assert!(
            (ei / lin - 1.0).abs() < 0.01,
            "x = {x}: nonlinear {ei:.4e} vs linear {lin:.4e} m/N"
        );
    }
    // Order of magnitude of the textbook two-string estimate L/(4(T_cw + T_mw)) = 0.362 mm/N
    // (§4.5, droppers rigid): the mid-span elasticity must be of that order and above it.
    assert!(
        e[3] > 0.362e-3 && e[3] < 2.0 * 0.362e-3,
        "mid-span {:.4} mm/N",
        e[3] * 1e3
    );
    assert!(
        e[0] < e[3],
        "support {:.4} vs mid-span {:.4} mm/N",
        e[0] * 1e3,
        e[3] * 1e3
    );
}

fn run(c: &Config, speed_kmh: f64) -> (Model, RunOutput) {
    let model = Model::new(c, speed_kmh / 3.6).unwrap();
    let out = Run::new(&model).unwrap().finish().unwrap();
    (model, out)
}

#[test]
fn mean_contact_force_equals_the_uplift_in_the_long_time_mean() {
    // Time average of the pantograph equations (eq. 11): the inertia and damper terms average
    // out, so F_m = F − k_roof·mean(q_lowest). 2002 pantograph (k_roof = 50 N/m), 250 km/h, over
    // the window and over everything after the start-up span.
    let mut c = config("en50318_2002");
    c.simulation.element_length_m = 0.5;
    let (model, out) = run(&c, 250.0);
    let f = model.config.uplift_n(model.speed_m_s);
    let k_roof = c.pantograph.stiffness_n_m[1];
    let start = out.time_s.iter().position(|&t| t > 1.0).unwrap();
    let n = (out.time_s.len() - start) as f64;
    let mean_force = out.contact_force_n[0][start..].iter().sum::<f64>() / n;
    let mean_frame = out.frame_displacement_m[0][start..].iter().sum::<f64>() / n;
    let expected = f - k_roof * mean_frame;
    assert!(
        (mean_force / expected - 1.0).abs() < 0.005,
        "F_m {mean_force:.3} vs {expected:.3} N"
    );
    assert!((mean_force / f - 1.0).abs() < 0.05);
    let stats = en50318::statistics(&model, &out, 0);
    assert!(stats.samples > 1000);
    assert!((stats.stat_max_n - stats.mean_n - 3.0 * stats.std_n).abs() < 1e-9);
}

/// RMS difference of the 20 Hz filtered contact force of two runs on the coarser time grid.
fn filtered_difference(a: &(Model, RunOutput), b: &(Model, RunOutput)) -> f64 {
    let fa = low_pass(
        &a.1.contact_force_n[0],
        20.0,
        1.0 / a.0.config.simulation.dt_s,
    );
    let fb = low_pass(
        &b.1.contact_force_n[0],
        20.0,
        1.0 / b.0.config.simulation.dt_s,
    );
    let ratio = (a.0.config.simulation.dt_s / b.0.config.simulation.dt_s).round() as usize;
    let (lo, hi) = a.0.config.window_m();
    let idx: Vec<usize> = (0..fa.len())
        .filter(|&i| (lo..=hi).contains(&a.1.position_m[0][i]))
        .collect();
    let ss: f64 = idx.iter().map(|&i| (fa[i] - fb[i * ratio]).powi(2)).sum();
    (ss / idx.len() as f64).sqrt()
}

#[test]
fn contact_force_converges_in_time_step_and_element_length() {
    // 5 spans of the 2018 catenary at 320 km/h. Halving Δt (2, 1, 0.5 ms at h = 0.5 m): Newmark's
    // average acceleration is second order, the observed order must be ≈ 2. Halving h (0.5,
    // 0.25, 0.125 m at Δt = 0.5 ms): observed ≈ 2 as well (1.1 from 1 m to 0.5 m, where the
    // head bouncing on a single node mass, √(k_s/ρh)/2π ≈ 30 Hz, is still inside the band).
    let dts = [2e-3, 1e-3, 5e-4];
    let r: Vec<_> = dts
        .iter()
        .map(|&dt| run(&short_2018(5, 0.5, dt), 320.0))
        .collect();
    let (e1, e2) = (
        filtered_difference(&r[0], &r[1]),
        filtered_difference(&r[1], &r[2]),
    );
    let p_dt = (e1 / e2).log2();
    assert!(
        p_dt > 1.6 && p_dt < 2.6,
        "time-step order {p_dt:.2} (differences {e1:.3}, {e2:.3} N)"
    );
    let hs = [0.5, 0.25, 0.125];
    let r: Vec<_> = hs
        .iter()
        .map(|&h| run(&short_2018(5, h, 5e-4), 320.0))
        .collect();
    let (e1, e2) = (
        filtered_difference(&r[0], &r[1]),
        filtered_difference(&r[1], &r[2]),
    );
    let p_h = (e1 / e2).log2();
    assert!(
        p_h > 1.6,
        "element-length order {p_h:.2} (differences {e1:.3}, {e2:.3} N)"
    );
    let std = en50318::statistics(&r[2].0, &r[2].1, 0).std_n;
    assert!(
        e2 < 0.06 * std,
        "h: 0.25 → 0.125 m changes the force by {e2:.2} N RMS (σ = {std:.1} N)"
    );
}

#[test]
fn results_are_bit_identical_whatever_the_thread_count() {
    for linearised in [false, true] {
        let mut c = short_2018(5, 1.0, 2e-3);
        c.simulation.linearised_cables = linearised;
        let go = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| run(&c, 300.0).1)
        };
        let (a, b) = (go(1), go(2));
        assert_eq!(a.contact_force_n, b.contact_force_n);
        assert_eq!(a.support_uplift_m, b.support_uplift_m);
    }
}

#[test]
fn two_pantographs_run_in_the_same_model() {
    let mut c = short_2018(8, 1.0, 2e-3);
    c.train.pantograph_offsets_m = vec![0.0, 110.0];
    c.simulation.evaluation_first_span = 4;
    let (model, out) = run(&c, 275.0);
    assert_eq!(out.contact_force_n.len(), 2);
    let lead = en50318::statistics(&model, &out, 0);
    let trail = en50318::statistics(&model, &out, 1);
    let f = c.uplift_n(275.0 / 3.6);
    for s in [lead, trail] {
        assert!(s.samples > 100 && (s.mean_n / f - 1.0).abs() < 0.1, "{s:?}");
    }
}

fn expect_err(text: &str) -> Error {
    Config::from_toml(text).expect_err("must be rejected")
}

#[test]
fn bad_data_is_rejected_before_any_time_stepping() {
    let base = data("en50318_2018");
    // Unknown key, with its path.
    let e = expect_err(&base.replace("ea_n = 2.0e5", "ea_n = 2.0e5\nstifness = 3.0"));
    match e {
        Error::Config { path, message } => {
            assert_eq!(path, "catenary.droppers.stifness", "{message}");
            assert!(message.contains("unknown field"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    // Dropper outside its span.
    let e = expect_err(&base.replace("44.75, 50.5]", "44.75, 56.0]"));
    assert!(
        matches!(&e, Error::OutOfRange { parameter, value, .. } if parameter == "catenary.droppers.positions_m[8]" && *value == 56.0),
        "{e}"
    );
    // Non-positive tension and mass.
    let e = expect_err(&base.replace("tension_n = 22000.0", "tension_n = -1.0"));
    assert!(
        matches!(&e, Error::OutOfRange { parameter, .. } if parameter == "catenary.contact_wire.tension_n"),
        "{e}"
    );
    let e = expect_err(&base.replace("masses_kg = [7.5, 9.0, 6.0]", "masses_kg = [7.5, 0.0, 6.0]"));
    assert!(
        matches!(&e, Error::OutOfRange { parameter, .. } if parameter == "pantograph.masses_kg[1]"),
        "{e}"
    );
    // Speed at or above the wave speed (459.6 km/h).
    let c = config("en50318_2018");
    let e = Model::new(&c, 460.0 / 3.6).unwrap_err();
    assert!(
        matches!(&e, Error::OutOfRange { parameter, .. } if parameter == "speed_kmh"),
        "{e}"
    );
    assert!(e.to_string().contains("459.6"), "{e}");
    // Time step too coarse for the penalty stiffness (head on 50 kN/m: 13 Hz → Δt ≤ 3.9 ms).
    let mut c = config("en50318_2018");
    c.simulation.dt_s = 5e-3;
    let e = Model::new(&c, 300.0 / 3.6).unwrap_err();
    assert!(
        matches!(&e, Error::OutOfRange { parameter, .. } if parameter.contains("penalty")),
        "{e}"
    );
    // Droppers in compression from an impossible pre-sag.
    let mut c = config("en50318_2018");
    c.catenary.presag_m = 0.5;
    c.catenary.encumbrance_m = 1.2;
    let e = Model::new(&c, 300.0 / 3.6).unwrap_err();
    assert!(matches!(&e, Error::Config { .. }), "{e}");
}

#[test]
fn a_non_converged_step_stops_with_its_time_and_reason() {
    let mut c = short_2018(5, 1.0, 2e-3);
    c.simulation.max_iterations = 1;
    c.simulation.tolerance_n = 1e-9;
    let model = Model::new(&c, 300.0 / 3.6).unwrap();
    let e = Run::new(&model).unwrap().finish().unwrap_err();
    match e {
        Error::Diverged { time_s, reason } => {
            assert!((time_s - 2e-3).abs() < 1e-12, "stopped at {time_s}");
            assert!(
                reason.contains("did not converge in 1 iterations"),
                "{reason}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn irregularity_response_is_linear_for_small_amplitudes_and_a_table_is_equivalent() {
    // Eq. 17 with λ = 11.5 m (2 dropper intervals, the critical range of notes S17). While the
    // pantograph stays in contact the system is linear for small perturbations: doubling A from
    // 0.5 to 1 mm must double the change of the contact force. The same shape given as a 0.25 m
    // height table must give the same force as the closed form.
    let base = short_2018(5, 1.0, 2e-3);
    let force = |amplitude: f64| {
        let mut c = base.clone();
        c.irregularity.amplitude_m = amplitude;
        c.irregularity.wavelength_m = Some(11.5);
        run(&c, 275.0).1.contact_force_n[0].clone()
    };
    let (f0, f1, f2) = (force(0.0), force(0.0005), force(0.001));
    let rms = |a: &[f64], b: &[f64]| {
        (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / a.len() as f64).sqrt()
    };
    let (d1, d2) = (rms(&f1, &f0), rms(&f2, &f0));
    assert!(
        d1 > 0.5,
        "the irregularity must change the force: {d1:.3} N RMS"
    );
    assert!(
        (d2 / d1 - 2.0).abs() < 0.1,
        "response {d1:.3} → {d2:.3} N RMS for A 0.5 → 1 mm"
    );
    let mut c = base.clone();
    c.irregularity.profile_m = (0..=1100)
        .map(|i| {
            let x = 0.25 * i as f64;
            [
                x,
                0.5 * 0.001 * (1.0 - (2.0 * std::f64::consts::PI * x / 11.5).cos()),
            ]
        })
        .collect();
    let table = run(&c, 275.0).1.contact_force_n[0].clone();
    // Linear interpolation of a 0.25 m table of a 11.5 m cosine: height error ≤ A·(πh/λ)²/2.
    assert!(
        rms(&table, &f2) < 0.02 * d2,
        "harmonic vs table: {:.4} N RMS",
        rms(&table, &f2)
    );
}

/// The geometrically exact 3-D reference of the model comparisons below: 5 spans of the 2018
/// catenary at 320 km/h with the validation's numerics (h = 0.25 m, Δt = 0.5 ms), run once.
fn exact_5_span_reference() -> &'static (Model, RunOutput) {
    static REFERENCE: std::sync::OnceLock<(Model, RunOutput)> = std::sync::OnceLock::new();
    REFERENCE.get_or_init(|| {
        let mut c = short_2018(5, 0.25, 5e-4);
        c.simulation.stepping = Stepping::Converged;
        run(&c, 320.0)
    })
}

/// The acceptance of a faster path `b` against the reference `a`: mean, σ, σ 0–5/5–20
/// Hz within 0.5 %, F_m ± 3σ within 0.5 % of F_m (F_m − 3σ can be near zero, −19.6 N here:
/// relative to itself the measure is meaningless), actual max/min within `max_min_n` (the
/// acceptance: 1 N), support uplift within 0.5 mm, the same contact loss.
fn assert_within_acceptance_tolerances(
    a: &(Model, RunOutput),
    b: &(Model, RunOutput),
    max_min_n: f64,
) {
    assert_eq!(a.0.free_dofs(), b.0.free_dofs());
    let (sa, sb) = (
        en50318::statistics(&a.0, &a.1, 0),
        en50318::statistics(&b.0, &b.1, 0),
    );
    let relative = [
        (sa.mean_n, sb.mean_n, "mean", sa.mean_n),
        (sa.std_n, sb.std_n, "σ", sa.std_n),
        (sa.std_0_5hz_n, sb.std_0_5hz_n, "σ 0–5 Hz", sa.std_0_5hz_n),
        (
            sa.std_5_20hz_n,
            sb.std_5_20hz_n,
            "σ 5–20 Hz",
            sa.std_5_20hz_n,
        ),
        (sa.stat_max_n, sb.stat_max_n, "F_m + 3σ", sa.mean_n),
        (sa.stat_min_n, sb.stat_min_n, "F_m − 3σ", sa.mean_n),
    ];
    for (x, y, what, of) in relative {
        assert!(
            (x - y).abs() <= 0.005 * of.abs(),
            "{what}: reference {x:.3} vs {y:.3}\n{sa:?}\n{sb:?}"
        );
    }
    for (x, y, what) in [(sa.max_n, sb.max_n, "max"), (sa.min_n, sb.min_n, "min")] {
        assert!(
            (x - y).abs() <= max_min_n,
            "{what}: reference {x:.3} vs {y:.3}"
        );
    }
    let uplift = (sa.uplift_support_max_mm - sb.uplift_support_max_mm).abs();
    assert!(uplift <= 0.5, "support uplift differs by {uplift:.3} mm");
    assert_eq!(sa.contact_loss_pct, sb.contact_loss_pct);
}

/// Mean residual checks per step of a run.
fn mean_iterations(o: &RunOutput) -> f64 {
    o.iterations.iter().map(|&i| f64::from(i)).sum::<f64>() / o.iterations.len() as f64
}

#[test]
fn linearised_cables_reproduce_the_exact_statistics() {
    // Linearising the wires about the static state neglects the change of their tension with
    // the dynamic stretch, of second order in the wire slopes and displacements; droppers and
    // contact stay exact. Observed: mean 0.002 %, σ 0.09 %, F_m − 3σ 0.17 N, max/min 0.3/0.7 N,
    // 0.005 mm.
    let a = exact_5_span_reference();
    let mut lin = short_2018(5, 0.25, 5e-4);
    lin.simulation.linearised_cables = true;
    let b = run(&lin, 320.0);
    assert_within_acceptance_tolerances(a, &b, 1.0);
    // One element pass and one solve per step when no dropper changes state: at most two
    // residual checks on average (the exact elements need about three).
    let (ia, ib) = (mean_iterations(&a.1), mean_iterations(&b.1));
    assert!(
        ib < ia - 0.5,
        "residual checks per step: exact {ia:.2}, linearised {ib:.2}"
    );
}

#[test]
fn one_pass_stepping_reproduces_the_converged_statistics() {
    // The one-pass stepping evaluates the exact cable forces once per step and carries their
    // change over the update into the next step; the equilibrium defect it leaves (tens of N
    // along track, ≈ 1 N across: `one_pass_defect_of_the_exact_cables_stays_small`) is
    // nanometres to a fraction of a micrometre, so the statistics must agree far inside the
    // acceptance tolerances: 0.05 N on the actual max/min here (observed 2002/2018 full
    // length: 0.02 / 0.004 N).
    let a = exact_5_span_reference();
    let mut c = short_2018(5, 0.25, 5e-4);
    c.simulation.stepping = Stepping::OnePass;
    let b = run(&c, 320.0);
    assert_within_acceptance_tolerances(a, &b, 0.05);
    let (ia, ib) = (mean_iterations(&a.1), mean_iterations(&b.1));
    let steps = b.1.time_s.len();
    assert!(
        ib < ia - 0.5 && b.1.converged_steps < steps / 5,
        "residual checks per step: converged {ia:.2}, one-pass {ib:.2}; {} of {steps} steps iterated",
        b.1.converged_steps
    );
    // The contact wire's kink under the head takes a few bars beyond the one-pass stability
    // bound now and then: those steps iterate these bars (and stay one-pass).
    let out = &b.1;
    assert!(
        out.iterated_bar_steps > 0 && out.converged_steps == 0,
        "{} steps with iterated bars, {} converged",
        out.iterated_bar_steps,
        out.converged_steps
    );
}

#[test]
fn one_pass_steps_beyond_their_stability_bound_are_iterated_to_convergence() {
    // Δt = 2 ms on h = 0.5 m: the lagged change of the cables' tangent has ω·Δt > 2 (a one-pass
    // run of this case grows without bound within 0.6 s), so nearly every step is iterated and
    // the run equals the converged one to the tolerance's effect (observed 4e-4 N on max).
    let mut c = short_2018(5, 0.5, 2e-3);
    c.simulation.stepping = Stepping::Converged;
    let a = run(&c, 320.0);
    c.simulation.stepping = Stepping::OnePass;
    let b = run(&c, 320.0);
    let steps = b.1.time_s.len();
    assert!(
        b.1.converged_steps > steps * 9 / 10,
        "{} of {steps} steps iterated",
        b.1.converged_steps
    );
    assert_within_acceptance_tolerances(&a, &b, 0.01);
}

/// The vertical plane numbers one DOF per node (the vertical one, by node) and one held DOF
/// for every along-track and lateral one; its static out-of-balance force at u = 0 is the 3-D
/// structure's at every vertical DOF (chords carry the cables' vertical force, the loads and
/// support springs moved with their DOFs, the springs on the same vertical DOFs), and the held DOF is fixed and stays at zero
/// through a run with droppers slackening (5 spans of 2018, an irregularity of 20 mm at 8 m).
#[test]
fn vertical_plane_numbers_one_dof_per_node_and_holds_the_others_at_zero() {
    let mut c = short_2018(5, 0.5, 1e-3);
    let cat = Catenary::build(&c.catenary, c.simulation.element_length_m).unwrap();
    let full = cat
        .structure
        .static_residual(&vec![0.0; cat.structure.dofs()]);
    let plane = cat.clone().into_vertical_plane();
    let s = &plane.structure;
    let nodes = s.coords.len();
    assert_eq!(s.dofs(), nodes + 1);
    assert!(s.fixed[s.held_dof()]);
    let r = s.static_residual(&vec![0.0; s.dofs()]);
    let scale = full.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1.0);
    for n in 0..nodes {
        assert_eq!((s.dof(n, 0), s.dof(n, 1), s.dof(n, 2)), (nodes, nodes, n));
        let (x, y) = (full[cat.structure.dof(n, 2)], r[n]);
        assert!(
            (x - y).abs() <= 1e-9 * scale,
            "node {n}: 3-D {x} N, plane {y} N"
        );
        assert_eq!(s.fixed[n], cat.structure.fixed[cat.structure.dof(n, 2)]);
    }
    let vertical_springs = |s: &pcspark_core::dynamics::structure::Structure| -> Vec<(usize, f64)> {
        let node_of = |d: usize| (0..s.coords.len()).find(|&n| s.dof(n, 2) == d);
        let on_vertical = s
            .springs
            .iter()
            .filter_map(|sp| Some((node_of(sp.dof)?, sp.stiffness_n_m)));
        on_vertical.collect()
    };
    let springs = vertical_springs(&cat.structure);
    assert!(!springs.is_empty());
    assert_eq!(
        springs,
        vertical_springs(s),
        "support springs on the same vertical DOFs"
    );
    c.simulation.vertical_plane = true;
    c.irregularity.amplitude_m = 0.02;
    c.irregularity.wavelength_m = Some(8.0);
    let model = Model::new(&c, 320.0 / 3.6).unwrap();
    let mut run = Run::new(&model).unwrap();
    let held = model.catenary.structure.held_dof();
    for _ in 0..400 {
        run.step().unwrap();
        let u = run.state().u[held];
        assert_eq!(u.to_bits(), 0, "held DOF at {u} m");
    }
    let out = run.finish().unwrap();
    let slack: u32 = out.slack_droppers.iter().sum();
    assert!(slack > 0, "droppers slacken in the test");
}

#[test]
fn vertical_plane_model_reproduces_the_3d_statistics() {
    // 5 spans of the 2018 catenary at 320 km/h with the validation's numerics (h = 0.25 m,
    // Δt = 0.5 ms). The vertical-plane model drops the along-track and lateral motion and the
    // axial stretching of the wires; their effect on the vertical forces is of second order in
    // the wire slopes (contact wire < 0.01, messenger < 0.2 near the supports).
    let full = short_2018(5, 0.25, 5e-4);
    let mut plane = full.clone();
    plane.simulation.vertical_plane = true;
    let a = exact_5_span_reference();
    let b = run(&plane, 320.0);
    // Only the vertical DOF of each wire node moves (the four wire ends are held) and the heads.
    let nodes = b.0.catenary.structure.coords.len();
    assert_eq!(b.0.free_dofs(), nodes - 4 + full.pantograph.masses_kg.len());
    let (sa, sb) = (
        en50318::statistics(&a.0, &a.1, 0),
        en50318::statistics(&b.0, &b.1, 0),
    );
    // Largest static messenger slope 0.040: slope² = 0.16 %, so 1 % on the mean, σ and support
    // uplift is six times the second-order estimate; the extremes (single filtered samples) get
    // 5 % of σ and the RMS of the filtered difference 2 % of σ, both well below the 6 % of σ the
    // accepted mesh (h = 0.25 m) is from h = 0.125 m. Observed: mean 0.04 %, σ 0.23 %, extremes
    // 0.4 % of σ, filtered RMS 0.7 % of σ, support uplift 0.2 %.
    let cat = &a.0.catenary;
    let slope = cat.messenger_wires[0]
        .windows(2)
        .map(|w| {
            let [p, q] = [w[0], w[1]].map(|n| cat.structure.coords[n]);
            ((q[2] - p[2]) / (q[0] - p[0])).abs()
        })
        .fold(0.0, f64::max);
    assert!(slope < 0.05, "messenger slope {slope}");
    let close = |x: f64, y: f64, scale: f64, what: &str| {
        assert!(
            (x - y).abs() < 0.01 * scale,
            "{what}: 3-D {x:.3} vs vertical plane {y:.3}\n{sa:?}\n{sb:?}"
        );
    };
    close(sa.mean_n, sb.mean_n, sa.mean_n, "mean");
    close(sa.std_n, sb.std_n, sa.std_n, "σ");
    for (x, y, what) in [
        (sa.stat_max_n, sb.stat_max_n, "statistical max"),
        (sa.stat_min_n, sb.stat_min_n, "statistical min"),
        (sa.max_n, sb.max_n, "max"),
        (sa.min_n, sb.min_n, "min"),
    ] {
        close(x, y, 5.0 * sa.std_n, what);
    }
    let uplift = sa.uplift_support_max_mm;
    close(uplift, sb.uplift_support_max_mm, uplift, "support uplift");
    assert_eq!(sa.contact_loss_pct, sb.contact_loss_pct);
    let rms = filtered_difference(a, &b);
    assert!(rms < 0.02 * sa.std_n, "filtered RMS difference {rms:.3} N");
}
