//! Wind on the catenary against independent references: the taut wire under a uniform
//! lateral load (q L²/8T), the catenary's static blow-off against a hand calculation, the
//! aerodynamic damping of a span in steady wind (ρ U D C_D), the generated field's spectra and
//! coherence through the coarse-grid interpolation, zero wind = calm bit for bit, thread-count
//! independence, and the errors of bad `[wind]` data.

use pcspark_core::Error;
use pcspark_core::dynamics::aero::{AeroLoad, FieldFrame};
use pcspark_core::dynamics::catenary::Catenary;
use pcspark_core::dynamics::config::Stepping;
use pcspark_core::dynamics::element::Bar;
use pcspark_core::dynamics::integrator::Newmark;
use pcspark_core::dynamics::sparse::Cholesky;
use pcspark_core::dynamics::structure::Structure;
use pcspark_core::dynamics::wind_config::{WindConfig, WireAeroConfig};
use pcspark_core::dynamics::{Config, Model, Run, RunOutput, statics};
use pcspark_core::wind::WindConditions;
use pcspark_core::wind::grid::{GridField, GridSampling};

const RHO_AIR: f64 = 1.225;

fn data(name: &str) -> String {
    let path = format!(
        "{}/../../python/pcspark/data/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(path).expect("shipped example")
}

/// A `[wind]` table parsed from TOML text (the defaults of every other key).
fn wind(text: &str) -> WindConfig {
    toml::from_str(text).expect("valid [wind] table")
}

/// A horizontal wire of span `l` in `n` elements with horizontal tension `t` held by a balance
/// weight at the far end (which slides along track), no gravity, lumped mass ρ·h per node.
fn wire(l: f64, n: usize, t: f64, rho: f64) -> (Structure, Vec<usize>) {
    let mut s = Structure::default();
    let h = l / n as f64;
    let nodes: Vec<usize> = (0..=n)
        .map(|i| s.add_node([i as f64 * h, 0.0, 0.0]))
        .collect();
    for (i, &node) in nodes.iter().enumerate() {
        s.mass_kg[node] = if i == 0 || i == n { 0.5 } else { 1.0 } * rho * h;
    }
    for i in 0..n {
        s.bars.push(Bar {
            nodes: [i, i + 1],
            l0_m: Bar::unstrained_length_m(h, t, 1.5e7),
            ea_n: 1.5e7,
            tension_only: false,
        });
    }
    s.fixed[0..3].fill(true);
    s.fixed[3 * n + 1..3 * n + 3].fill(true);
    s.load_n[3 * n] = t;
    (s, nodes)
}

/// 20 m/s horizontal wind at 6 m over open country (z0 = 0.05 m), Davenport C = 16.
fn open_country_20_m_s() -> WindConditions {
    WindConditions {
        mean_speed_m_s: 20.0,
        attack_angle_rad: 0.0,
        height_m: 6.0,
        roughness_m: 0.05,
        coherence_decay: 16.0,
    }
}

/// The field frame of a line of `length_m` from x = 0, run for 1 s.
fn frame(length_m: f64) -> FieldFrame {
    FieldFrame {
        origin_m: 0.0,
        length_m,
        duration_s: 1.0,
        offset_s: 0.0,
    }
}

fn wire_aero(diameter_m: f64) -> WireAeroConfig {
    WireAeroConfig {
        diameter_m,
        drag_coefficients: vec![[0.0, 1.2]],
        lift_coefficients: vec![[0.0, 0.0]],
    }
}

/// Mid-span deflection of a taut string under a uniform steady load: q L²/(8T), along the wind.
#[test]
fn taut_wire_deflects_by_q_l2_over_8t_along_the_wind() {
    let (l, t, d) = (60.0, 20_000.0, 0.0144);
    let (s, nodes) = wire(l, 60, t, 1.35);
    for angle in [0.0f64, 40.0] {
        let w = wind(&format!(
            "speed_m_s = 25.0\nattack_angle_deg = {angle}\nturbulence = \"none\""
        ));
        let aero = AeroLoad::new(&s, &[(&nodes, &wire_aero(d))], &w, &frame(l), 1.0)
            .unwrap()
            .unwrap();
        let u = statics::solve(&s, &aero.mean_load_n(s.dofs()), 1e-5).unwrap();
        let q = 0.5 * RHO_AIR * 25.0 * 25.0 * d * 1.2;
        let want = q * l * l / (8.0 * t);
        let mid = nodes[30];
        let (dy, dz) = (u[3 * mid + 1], u[3 * mid + 2]);
        let (sin, cos) = angle.to_radians().sin_cos();
        assert!(
            (dy / (want * cos) - 1.0).abs() < 1e-3,
            "{dy} vs {}",
            want * cos
        );
        assert!(
            (dz - want * sin).abs() < 1e-3 * want,
            "{dz} vs {}",
            want * sin
        );
    }
}

/// The EN 50318:2002 catenary shortened to 5 spans (h = 1 m), its mid-span blow-off in span 2.
fn blow_off(contact_d: f64, messenger_d: f64) -> (f64, f64) {
    let mut c = Config::from_toml(&data("en50318_2002")).unwrap();
    c.catenary.spans = Some(5);
    c.simulation.element_length_m = 1.0;
    c.simulation.evaluation_first_span = 1;
    c.simulation.evaluation_spans = 2;
    let cat = Catenary::build(&c.catenary, 1.0).unwrap();
    let mut w = wind("speed_m_s = 20.0\nturbulence = \"none\"");
    w.contact_wire.diameter_m = contact_d;
    w.messenger_wire.diameter_m = messenger_d;
    let aero = AeroLoad::for_catenary(&cat, &w, &frame(300.0), 1.0)
        .unwrap()
        .unwrap();
    let s = &cat.structure;
    let u = statics::solve(s, &aero.mean_load_n(s.dofs()), 1e-4).unwrap();
    let at = |nodes: &[usize]| {
        let n = *nodes
            .iter()
            .find(|&&n| (s.coords[n][0] - 150.0).abs() < 1e-9)
            .unwrap();
        u[3 * n + 1]
    };
    (at(&cat.contact_wires[0]), at(&cat.messenger_wires[0]))
}

/// Hand calculation (EN 50318:2002 data: L = 60 m, T_c = 20 kN, T_m = 16 kN; U = 20 m/s,
/// C_D = 1.2, ρ = 1.225 kg/m³): q = ½ρU²D C_D; each wire is held laterally at every support,
/// so a span is a string: y = q L²/(8T). (a) Diameters with q/T equal on both wires
/// (D_m = D_c·T_m/T_c = 11.52 mm): the droppers stay vertical and both wires blow off by
/// 4.234·3600/160 000 = 0.09526 m. (b) Shipped diameters 14.4 / 14.0 mm: alone the contact wire
/// would blow off 0.09526 m, the messenger 4.116·3600/128 000 = 0.1158 m; rigidly coupled by the
/// droppers both would move (q_c + q_m)L²/(8(T_c + T_m)) = 0.1044 m. The droppers (pendulums,
/// lateral stiffness F/l ≈ 100 N/m each) couple them partly: the contact wire lies between.
#[test]
fn catenary_blow_off_matches_the_hand_calculation() {
    let (c, m) = blow_off(0.0144, 0.0144 * 16.0 / 20.0);
    assert!((c / 0.09526 - 1.0).abs() < 0.01, "contact {c}");
    assert!((m / 0.09526 - 1.0).abs() < 0.01, "messenger {m}");
    let (c, m) = blow_off(0.0144, 0.014);
    assert!(c > 0.09526 && c < 0.1044, "contact {c}");
    assert!(m > 0.1044 && m < 0.1158, "messenger {m}");
}

/// Free decay of a wire in steady wind by Newmark with modified Newton (the run's scheme, no
/// structural damping); returns the lateral and vertical mid-span displacement histories from
/// the static equilibrium.
fn free_decay(u_wind: f64, steps: usize, dt: f64) -> (Vec<f64>, Vec<f64>) {
    let (l, n, t, rho) = (50.0, 50, 20_000.0, 1.35);
    let (s, nodes) = wire(l, n, t, rho);
    let w = wind(&format!("speed_m_s = {u_wind}\nturbulence = \"none\""));
    let aero = AeroLoad::new(&s, &[(&nodes, &wire_aero(0.0144))], &w, &frame(l), 1.0)
        .unwrap()
        .unwrap();
    let dofs = s.dofs();
    let u0 = statics::solve(&s, &aero.mean_load_n(dofs), 1e-5).unwrap();
    let nm = Newmark {
        beta: 0.25,
        gamma: 0.5,
        dt_s: dt,
    };
    let mut k = s.tangent_triplets(&u0);
    for i in 0..dofs {
        let m = if s.fixed[i] {
            1.0
        } else {
            nm.mass_coef() * s.mass_kg[i / 3]
        };
        k.push((i, i, m));
    }
    let sym = pcspark_core::dynamics::sparse::SymMatrix::from_triplets(dofs, &k).unwrap();
    let mut chol = Cholesky::new(&sym).unwrap();
    let mut u = u0.clone();
    for (i, &node) in nodes.iter().enumerate() {
        let shape = (std::f64::consts::PI * i as f64 / n as f64).sin();
        u[3 * node + 1] += 0.01 * shape;
        u[3 * node + 2] += 0.01 * shape;
    }
    let (mut v, mut a) = (vec![0.0; dofs], vec![0.0; dofs]);
    let residual = |u: &[f64], v: &[f64], a: &[f64]| {
        let mut r = s.static_residual(u);
        aero.add_forces(Some(v), 0.0, false, -1.0, &mut r);
        for i in 0..dofs {
            r[i] = if s.fixed[i] {
                0.0
            } else {
                r[i] + s.mass_kg[i / 3] * a[i]
            };
        }
        r
    };
    let r0 = residual(&u, &v, &a);
    for i in 0..dofs {
        if !s.fixed[i] {
            a[i] = -r0[i] / s.mass_kg[i / 3];
        }
    }
    let mid = nodes[n / 2];
    let (mut lateral, mut vertical) = (Vec::new(), Vec::new());
    for _ in 0..steps {
        let (up, vp, ap) = (u.clone(), v.clone(), a.clone());
        for i in 0..dofs {
            u[i] = nm.predict(up[i], vp[i], ap[i]);
        }
        for _ in 0..50 {
            for i in 0..dofs {
                (a[i], v[i]) = nm.kinematics(u[i], up[i], vp[i], ap[i]);
            }
            let mut r = residual(&u, &v, &a);
            if r.iter().fold(0.0f64, |m, x| m.max(x.abs())) < 1e-5 {
                break;
            }
            chol.solve_in_place(&mut r);
            for i in 0..dofs {
                u[i] -= r[i];
            }
        }
        lateral.push(u[3 * mid + 1] - u0[3 * mid + 1]);
        vertical.push(u[3 * mid + 2] - u0[3 * mid + 2]);
    }
    (lateral, vertical)
}

/// Decay rate (1/s) of an oscillating record from the log of its successive positive peaks.
fn decay_rate(x: &[f64], dt: f64) -> f64 {
    let peaks: Vec<(f64, f64)> = (1..x.len() - 1)
        .filter(|&i| x[i] > x[i - 1] && x[i] >= x[i + 1] && x[i] > 0.0)
        .map(|i| (i as f64 * dt, x[i].ln()))
        .collect();
    // Least-squares slope of ln(peak) over time.
    let n = peaks.len() as f64;
    let (mt, my) = peaks
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
    let num: f64 = peaks.iter().map(|p| (p.0 - mt) * (p.1 - my)).sum();
    let den: f64 = peaks.iter().map(|p| (p.0 - mt).powi(2)).sum();
    -num / den
}

/// Linearised aerodynamic damping of a wire in steady wind U (C_D const, C_L = 0): ρ U D C_D per
/// unit length along the wind, ½ ρ U D C_D across it; with uniform mass ρ_w every mode decays at
/// c/(2ρ_w). 50 m span, 20 kN, 1.35 kg/m, U = 20 m/s, D = 14.4 mm: 0.1568 and 0.0784 1/s.
#[test]
fn free_decay_in_steady_wind_gives_the_aerodynamic_damping() {
    let dt = 5e-3;
    let (lateral, vertical) = free_decay(20.0, 2400, dt);
    let c = RHO_AIR * 20.0 * 0.0144 * 1.2;
    let (along, across) = (c / (2.0 * 1.35), 0.5 * c / (2.0 * 1.35));
    let (got_a, got_c) = (decay_rate(&lateral, dt), decay_rate(&vertical, dt));
    assert!((got_a / along - 1.0).abs() < 0.03, "{got_a} vs {along}");
    assert!((got_c / across - 1.0).abs() < 0.03, "{got_c} vs {across}");
}

/// Band averages of the one-sided cross-periodogram of two full-period records, with the line
/// count of each band.
fn band_cross_psd(a: &[f64], b: &[f64], dt: f64, bands: &[(f64, f64)]) -> Vec<(f64, usize)> {
    use rustfft::FftPlanner;
    use rustfft::num_complex::Complex64;
    let n = a.len();
    let fft = FftPlanner::<f64>::new().plan_fft_forward(n);
    let spectrum = |x: &[f64]| {
        let mut buf: Vec<Complex64> = x.iter().map(|&v| Complex64::new(v, 0.0)).collect();
        fft.process(&mut buf);
        buf
    };
    let (fa, fb) = (spectrum(a), spectrum(b));
    let df = 1.0 / (n as f64 * dt);
    bands
        .iter()
        .map(|&(lo, hi)| {
            let ks: Vec<usize> = (1..n / 2)
                .filter(|&k| (lo..hi).contains(&(k as f64 * df)))
                .collect();
            let sum: f64 = ks
                .iter()
                .map(|&k| 2.0 * (fa[k] * fb[k].conj()).re * dt / n as f64)
                .sum();
            (sum / ks.len() as f64, ks.len())
        })
        .collect()
}

/// The field at grid points and at nodes between them (linear interpolation in space): mean,
/// variance, point spectra and co-spectra against the targets. At a node a fraction b of the
/// way from point i to i+1, u = (1 − b)u_i + b u_{i+1} has the spectrum S·((1−b)² + b² + 2b(1−b)ρ)
/// (ρ the Davenport coherence over one spacing) and the co-spectrum with a node at distance d the
/// same bilinear form: the closed form of the interpolation, equal to the Davenport target
/// S·coh(d) where ρ ≈ 1 and below it where the field is incoherent over one spacing.
#[test]
fn field_has_target_spectra_and_coherence_through_the_interpolation() {
    let c = open_country_20_m_s();
    let dt = 0.05;
    let n = 1 << 15;
    let sampling = GridSampling {
        length_m: 100.0,
        spacing_m: 5.0,
        dt_s: dt,
        duration_s: (n as f64 - 1.5) * dt,
        cutoff_hz: 5.0,
        frequency_step_hz: 1.0 / (n as f64 * dt),
        seed: 7,
    };
    let f = GridField::generate(&c, &sampling).unwrap();
    assert_eq!((f.points, f.steps), (21, n));
    // Variance of grid point 0 (|c_0| = 1 on every line): the discretised spectrum to 5 Hz,
    // against a fine quadrature of the target; mean zero over the period.
    let quad = |psd: &dyn Fn(f64) -> f64| -> f64 {
        let m = 500_000;
        (0..m)
            .map(|k| psd((k as f64 + 0.5) * 5.0 / m as f64) * 5.0 / m as f64)
            .sum()
    };
    let var = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64;
    let (su, sw) = (quad(&|f| c.along_wind_psd(f)), quad(&|f| c.vertical_psd(f)));
    assert!(
        (var(f.u_series(0)) / su - 1.0).abs() < 0.01,
        "{} vs {su}",
        var(f.u_series(0))
    );
    assert!(
        (var(f.w_series(0)) / sw - 1.0).abs() < 0.01,
        "{} vs {sw}",
        var(f.w_series(0))
    );
    for j in [0, 10, 20] {
        let mean = f.u_series(j).iter().sum::<f64>() / n as f64;
        assert!(mean.abs() < 1e-9, "mean {mean}");
    }
    // Interpolated nodes: x = 12.5 m (midway between points 2 and 3) and x = 26.0 m (b = 0.2
    // from point 5), 13.5 m apart; series built through the interpolation used by the runs.
    let node = |x: f64| -> (Vec<f64>, Vec<f64>) {
        let at = f.locate(x);
        (0..n)
            .map(|p| f.velocity_m_s(at, f.time_weight(p as f64 * dt)))
            .unzip()
    };
    let ((ua, wa), (ub, _)) = (node(12.5), node(26.0));
    let bands = [
        (0.02, 0.05),
        (0.05, 0.1),
        (0.1, 0.2),
        (0.2, 0.5),
        (0.5, 1.0),
        (1.0, 2.0),
        (2.0, 4.0),
    ];
    let rho = |fr: f64, d: f64| c.coherence(fr, d);
    // Closed-form target of the interpolated field between nodes with weights on grid points.
    let target = |fr: f64, wa: &[(usize, f64)], wb: &[(usize, f64)], psd: f64| -> f64 {
        let mut sum = 0.0;
        for &(i, a) in wa {
            for &(k, b) in wb {
                sum += a * b * rho(fr, 5.0 * (i as f64 - k as f64));
            }
        }
        psd * sum
    };
    let wa_pts = [(2usize, 0.5), (3usize, 0.5)];
    let wb_pts = [(5usize, 0.8), (6usize, 0.2)];
    let checks: [Check; 3] = [
        (&ua, &ua, &wa_pts, &wa_pts, true),
        (&wa, &wa, &wa_pts, &wa_pts, false),
        (&ua, &ub, &wa_pts, &wb_pts, true),
    ];
    for (x, y, px, py, along) in checks {
        let got = band_cross_psd(x, y, dt, &bands);
        for (&(lo, hi), &(value, lines)) in bands.iter().zip(&got) {
            // Band-averaged target on the same lines.
            let df = 1.0 / (n as f64 * dt);
            let ks: Vec<f64> = (1..n / 2)
                .map(|k| k as f64 * df)
                .filter(|fr| (lo..hi).contains(fr))
                .collect();
            let want = ks
                .iter()
                .map(|&fr| {
                    let psd = if along {
                        c.along_wind_psd(fr)
                    } else {
                        c.vertical_psd(fr)
                    };
                    target(fr, px, py, psd)
                })
                .sum::<f64>()
                / ks.len() as f64;
            let scale = ks
                .iter()
                .map(|&fr| {
                    if along {
                        c.along_wind_psd(fr)
                    } else {
                        c.vertical_psd(fr)
                    }
                })
                .sum::<f64>()
                / ks.len() as f64;
            // Sampling error of a band average of `lines` periodogram lines: about 1/√lines of
            // the auto-spectrum; 4 standard errors.
            let tol = 4.0 * scale / (lines as f64).sqrt();
            assert!(
                (value - want).abs() < tol,
                "band {lo}–{hi} Hz ({lines} lines): {value:.5} vs {want:.5} (tol {tol:.5})"
            );
        }
    }
    // At low frequency the interpolated node carries the full Davenport target S·coh(13.5 m).
    let low = band_cross_psd(&ua, &ub, dt, &[(0.02, 0.05)])[0].0;
    let davenport = c.along_wind_psd(0.035) * rho(0.035, 13.5);
    assert!((low / davenport - 1.0).abs() < 0.15, "{low} vs {davenport}");
}

/// Two series, the grid weights of their nodes, and whether they are u (else w).
type Check<'a> = (
    &'a [f64],
    &'a [f64],
    &'a [(usize, f64)],
    &'a [(usize, f64)],
    bool,
);

fn short_2002(spans: usize) -> Config {
    let mut c = Config::from_toml(&data("en50318_2002")).unwrap();
    c.catenary.spans = Some(spans);
    c.simulation.element_length_m = 1.0;
    c.simulation.dt_s = 2e-3;
    c.simulation.evaluation_first_span = 2;
    c.simulation.evaluation_spans = 1;
    c
}

fn run(c: &Config) -> RunOutput {
    let model = Model::new(c, 300.0 / 3.6).unwrap();
    Run::new(&model).unwrap().finish().unwrap()
}

#[test]
fn zero_wind_reproduces_the_calm_run_bit_for_bit() {
    let calm = short_2002(5);
    let mut zero = calm.clone();
    zero.wind = Some(wind("speed_m_s = 0.0\nattack_angle_deg = 40.0"));
    assert_eq!(run(&calm), run(&zero));
}

#[test]
fn a_windy_run_is_bit_identical_on_one_and_two_threads() {
    let mut c = short_2002(5);
    c.wind = Some(wind("speed_m_s = 30.0\nattack_angle_deg = 60.0\nseed = 3"));
    let go = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| run(&c))
    };
    let (a, b) = (go(1), go(2));
    assert_eq!(a, b);
    // The wind is felt: the contact wire is blown off laterally at mid-span and the contact
    // force differs from the calm run.
    let calm = run(&short_2002(5));
    assert_ne!(a.contact_force_n, calm.contact_force_n);
    let mid = &a.monitor_lateral_m[1];
    let mean = mid.iter().sum::<f64>() / mid.len() as f64;
    assert!(mean > 0.05, "mean lateral blow-off {mean}");
}

fn wind_error(table: &str) -> String {
    let speed = if table.starts_with("speed_m_s") {
        ""
    } else {
        "speed_m_s = 20.0\n"
    };
    let text = format!("{}\n[wind]\n{speed}{table}\n", data("en50318_2002"));
    Config::from_toml(&text)
        .expect_err("must be rejected")
        .to_string()
}

#[test]
fn bad_wind_data_is_rejected_with_key_path_value_range_and_unit() {
    let cases = [
        ("speed_m_s = -5.0", "wind.speed_m_s = -5 m/s", "[0, inf)"),
        (
            "attack_angle_deg = 95.0",
            "wind.attack_angle_deg = 95 deg",
            "[-90, 90]",
        ),
        (
            "[wind.contact_wire]\ndiameter_m = 0.0",
            "wind.contact_wire.diameter_m = 0 m",
            "[0.0001, 1]",
        ),
        (
            "[wind.messenger_wire]\ndiameter_m = 0.014\ndrag_coefficients = [[0.0, 1.2], [-10.0, 1.1]]",
            "wind.messenger_wire.drag_coefficients[1][0] = -10 deg",
            "angles must increase",
        ),
        (
            "[wind.contact_wire]\ndiameter_m = 0.014\nlift_coefficients = [[0.0, nan]]",
            "wind.contact_wire.lift_coefficients[0][1] = NaN -",
            "[-10, 10]",
        ),
        (
            "point_spacing_m = 80.0",
            "wind.point_spacing_m = 80 m",
            "[0.001, 60]",
        ),
    ];
    for (table, head, range) in cases {
        let e = wind_error(table);
        assert!(e.contains(head) && e.contains(range), "{table}: {e}");
    }
    // An unknown key names its path.
    let e = Config::from_toml(&format!(
        "{}\n[wind]\nspeed_m_s = 20.0\nspeeed = 1.0\n",
        data("en50318_2002")
    ))
    .unwrap_err();
    assert!(
        matches!(&e, Error::Config { path, .. } if path == "wind.speeed"),
        "{e}"
    );
}

/// The largest |ΔF| between the contact forces of two runs, N.
fn largest_force_difference_n(a: &RunOutput, b: &RunOutput) -> f64 {
    a.contact_force_n[0]
        .iter()
        .zip(&b.contact_force_n[0])
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn one_pass_stepping_in_wind_follows_the_converged_run() {
    // In wind the one-pass stepping takes its remainder and stability bound about the mean-wind
    // equilibrium (where K_eff's tangent is taken) and lags the aerodynamic force's change over
    // the update. The strongest Table 4 wind (30 m/s at 60°: the wires lifted and blown off, the
    // head losing contact) must leave the contact force within a fraction of a newton of the
    // converged stepping's at every step, with fewer residual checks.
    // The full EN 50318:2002 case: the lag error grows over seconds (at the calm limit
    // ρ < 0.81, every bar beyond it iterated, it reached 51 N).
    let mut c = Config::from_toml(&data("en50318_2002")).unwrap();
    c.wind = Some(wind("speed_m_s = 30.0\nattack_angle_deg = 60.0\nseed = 1"));
    let mut converged = c.clone();
    converged.simulation.stepping = Stepping::Converged;
    let (a, b) = (run(&converged), run(&c));
    let diff = largest_force_difference_n(&a, &b);
    let checks = |o: &RunOutput| {
        o.iterations.iter().map(|&i| f64::from(i)).sum::<f64>() / o.iterations.len() as f64
    };
    let (ia, ib) = (checks(&a), checks(&b));
    assert!(diff < 0.5, "largest contact-force difference {diff} N");
    assert!(
        ib < ia,
        "residual checks per step: converged {ia:.2}, one-pass {ib:.2}"
    );
    assert!(b.iterated_bar_steps > 0 && b.converged_steps == 0);
}

#[test]
fn linear_cables_in_wind_take_one_pass_and_follow_the_converged_run() {
    // Linear cables are linear about the calm static state, so their one-pass update is exact
    // apart from the aerodynamic force's change over the update beyond the mean wind's damping
    // that K_eff holds, which is lagged. Against the converged stepping at a tight tolerance the
    // contact force must stay within 0.2 N at every step (observed, coarse numerics: 0.07 N in
    // the vertical plane, 0.10 N with linearised cables; without the aerodynamic damping in K_eff
    // 0.25 and 0.74 N), with about two residual checks per step.
    for (vertical_plane, linearised_cables) in [(true, false), (false, true)] {
        let mut c = short_2002(5);
        c.simulation.vertical_plane = vertical_plane;
        c.simulation.linearised_cables = linearised_cables;
        c.wind = Some(wind("speed_m_s = 30.0\nattack_angle_deg = 60.0\nseed = 1"));
        let mut converged = c.clone();
        converged.simulation.stepping = Stepping::Converged;
        converged.simulation.tolerance_n = 1e-4;
        let (a, b) = (run(&converged), run(&c));
        let diff = largest_force_difference_n(&a, &b);
        let checks = |o: &RunOutput| {
            o.iterations.iter().map(|&i| f64::from(i)).sum::<f64>() / o.iterations.len() as f64
        };
        let (ia, ib) = (checks(&a), checks(&b));
        assert!(
            diff < 0.2,
            "vertical plane {vertical_plane}: largest contact-force difference {diff} N"
        );
        assert!(
            ib < ia - 0.5,
            "vertical plane {vertical_plane}: residual checks per step: converged {ia:.2}, one-pass {ib:.2}"
        );
    }
}

/// One field for a whole line: the part a model spans (grid points 36..52, samples 100..900 of
/// a 2 km line's field) holds the whole field's values at the same points and samples, bit for
/// bit, and is located and interpolated at the same positions and times.
#[test]
fn a_part_of_the_line_field_is_the_whole_field_there() {
    let c = open_country_20_m_s();
    let line = GridSampling {
        length_m: 2000.0,
        spacing_m: 5.0,
        dt_s: 0.02,
        duration_s: 30.0,
        cutoff_hz: 10.0,
        frequency_step_hz: 0.002,
        seed: 3,
    };
    let whole = GridField::generate(&c, &line).unwrap();
    let part = line.part((183.0, 257.0), (2.0, 17.99));
    assert_eq!(
        (part.points.clone(), part.samples.clone()),
        (36..53, 100..901)
    );
    let p = GridField::generate_part(&c, &line, &part).unwrap();
    assert_eq!((p.points, p.steps), (17, 801));
    for (k, j) in part.points.clone().enumerate() {
        assert_eq!(p.u_series(k), &whole.u_series(j)[part.samples.clone()]);
        assert_eq!(p.w_series(k), &whole.w_series(j)[part.samples.clone()]);
    }
    for (x, t) in [(190.3, 2.5), (251.0, 17.3), (222.2, 9.01)] {
        let (a, b) = (
            whole.velocity_m_s(whole.locate(x), whole.time_weight(t)),
            p.velocity_m_s(p.locate(x), p.time_weight(t)),
        );
        assert!(
            (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12,
            "{a:?} {b:?}"
        );
    }
    assert!(whole.u_series(40).iter().any(|&u| u.abs() > 0.5));
}
