//! Independent analytic checks of the catenary finite elements (reference notes §4):
//! taut-string frequencies and wave speed, their dispersion with E·I, the static sag of a cable
//! against the elastic catenary, and energy conservation of an undamped free vibration.

use faer::{Mat, Side};
use pcspark_core::dynamics::element::{Bar, Bend};
use pcspark_core::dynamics::integrator::Newmark;
use pcspark_core::dynamics::sparse::Cholesky;
use pcspark_core::dynamics::statics;
use pcspark_core::dynamics::structure::{GRAVITY_M_S2, Structure};

/// A single horizontal wire of span `l` in `n` elements, pretensioned to `t` (pinned ends:
/// vertical and lateral fixed, along-track fixed at both ends), lumped mass ρ·h per node.
fn wire(l: f64, n: usize, t: f64, rho: f64, ea: f64, ei: f64) -> Structure {
    let mut s = Structure::default();
    let h = l / n as f64;
    for i in 0..=n {
        let node = s.add_node([i as f64 * h, 0.0, 0.0]);
        let m = if i == 0 || i == n { 0.5 } else { 1.0 } * rho * h;
        s.mass_kg[node] += m;
    }
    for i in 0..n {
        s.bars.push(Bar {
            nodes: [i, i + 1],
            l0_m: Bar::unstrained_length_m(h, t, ea),
            ea_n: ea,
            tension_only: false,
        });
    }
    if ei > 0.0 {
        for i in 1..n {
            s.bends.push(Bend::new([i - 1, i, i + 1], h, h, ei));
        }
    }
    for end in [0, n] {
        s.fixed[3 * end..3 * end + 3].fill(true);
    }
    s
}

/// Vertical natural frequencies (Hz) of a wire, from the tangent at rest and the lumped mass.
fn vertical_frequencies_hz(s: &Structure) -> Vec<f64> {
    let free: Vec<usize> = (0..s.coords.len())
        .filter(|&i| !s.fixed[3 * i + 2])
        .collect();
    let pos: std::collections::HashMap<usize, usize> = free
        .iter()
        .enumerate()
        .map(|(k, &n)| (3 * n + 2, k))
        .collect();
    let mut a = Mat::<f64>::zeros(free.len(), free.len());
    for (i, j, v) in s.tangent_triplets(&vec![0.0; s.dofs()]) {
        if let (Some(&p), Some(&q)) = (pos.get(&i), pos.get(&j)) {
            let scale = (s.mass_kg[i / 3] * s.mass_kg[j / 3]).sqrt();
            a[(p, q)] += v / scale;
        }
    }
    let ev = a
        .self_adjoint_eigenvalues(Side::Lower)
        .expect("eigenvalues");
    ev.iter()
        .map(|l| l.sqrt() / (2.0 * std::f64::consts::PI))
        .collect()
}

/// Benchmark contact wire (reference notes §2.2): T = 22 kN, ρ = 1.35 kg/m, EI = 195 N·m².
const T: f64 = 22_000.0;
const RHO: f64 = 1.35;
const EA: f64 = 1.5e7;
const EI: f64 = 195.0;
const L: f64 = 55.0;

/// Pinned beam-string: ω_n² = (T k² + EI k⁴)/ρ, k = nπ/L (reference notes §4.1, §4.3).
fn exact_hz(n: usize, ei: f64) -> f64 {
    let k = n as f64 * std::f64::consts::PI / L;
    ((T * k * k + ei * k.powi(4)) / RHO).sqrt() / (2.0 * std::f64::consts::PI)
}

#[test]
fn taut_string_frequencies_give_the_wave_speed() {
    // c = √(T/ρ) = 127.66 m/s; f_n = n c / 2L = 1.16, 2.32, 3.48 Hz (§4.3). Linear elements
    // with lumped mass have the exact discrete spectrum f_h = c/(πh)·sin(kh/2) (a string's
    // finite-difference dispersion), i.e. the continuum value minus (kh)²/24.
    let elements = 220;
    let h = L / elements as f64;
    let f = vertical_frequencies_hz(&wire(L, elements, T, RHO, EA, 0.0));
    let c = (T / RHO).sqrt();
    assert!((c - 127.66).abs() < 0.01);
    for n in 1..=10 {
        let exact = n as f64 * c / (2.0 * L);
        let k = n as f64 * std::f64::consts::PI / L;
        let discrete = c / (std::f64::consts::PI * h) * (0.5 * k * h).sin();
        // The tension rises by EA·(stretch) only through the geometry; here the wire is straight.
        assert!(
            (f[n - 1] / discrete - 1.0).abs() < 1e-9,
            "mode {n}: {} vs discrete {discrete}",
            f[n - 1]
        );
        assert!(
            (f[n - 1] / exact - 1.0).abs() < 1.1 * (k * h).powi(2) / 24.0,
            "mode {n}: {} vs {exact}",
            f[n - 1]
        );
    }
    let from_mode_1 = 2.0 * L * f[0];
    assert!(
        (from_mode_1 - c).abs() < 0.03,
        "wave speed from mode 1: {from_mode_1} m/s"
    );
}

#[test]
fn frequency_error_is_second_order_in_the_element_length() {
    let err = |n: usize| {
        (vertical_frequencies_hz(&wire(L, n, T, RHO, EA, EI))[9] / exact_hz(10, EI) - 1.0).abs()
    };
    let (e1, e2, e3) = (err(55), err(110), err(220));
    let p1 = (e1 / e2).log2();
    let p2 = (e2 / e3).log2();
    assert!(
        (p1 - 2.0).abs() < 0.15 && (p2 - 2.0).abs() < 0.15,
        "observed orders {p1:.3}, {p2:.3} (errors {e1:.2e} {e2:.2e} {e3:.2e})"
    );
}

#[test]
fn bending_stiffness_gives_the_beam_string_dispersion() {
    // c(λ) = √((T + EI k²)/ρ): 127.9 m/s at λ = 10 m, 128.6 at 5 m, 133.1 at 2 m (§4.1).
    for (lambda, c_ref) in [(10.0, 127.9), (5.0, 128.6), (2.0, 133.1)] {
        let k: f64 = 2.0 * std::f64::consts::PI / lambda;
        assert!((((T + EI * k * k) / RHO).sqrt() - c_ref).abs() < 0.06);
    }
    // The FE ratio f(EI)/f(0) against the exact ratio, for modes from λ = 110 m to 2.75 m.
    let with = vertical_frequencies_hz(&wire(L, 550, T, RHO, EA, EI));
    let without = vertical_frequencies_hz(&wire(L, 550, T, RHO, EA, 0.0));
    for n in [1, 10, 20, 40] {
        let exact = exact_hz(n, EI) / exact_hz(n, 0.0);
        let fe = with[n - 1] / without[n - 1];
        assert!(
            (fe - exact).abs() < 0.02 * (exact - 1.0) + 1e-7,
            "mode {n}: FE ratio {fe} vs {exact}"
        );
    }
}

/// Mid-span sag of an elastic catenary of unstrained length `l0` between level supports `span`
/// apart (Irvine, Cable Structures, 1981; reference notes §3.2), horizontal tension by bisection.
fn elastic_catenary_sag(span: f64, l0: f64, w: f64, ea: f64) -> (f64, f64) {
    let v0 = -w * l0 / 2.0;
    let x_of = |h: f64| h * l0 / ea + (h / w) * (((v0 + w * l0) / h).asinh() - (v0 / h).asinh());
    let (mut lo, mut hi) = (1.0, 1e7);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if x_of(mid) > span { hi = mid } else { lo = mid }
    }
    let h = 0.5 * (lo + hi);
    let s = l0 / 2.0;
    let z = (v0 * s + w * s * s / 2.0) / ea
        + (((h * h + (v0 + w * s).powi(2)).sqrt()) - (h * h + v0 * v0).sqrt()) / w;
    (-z, h)
}

#[test]
fn static_sag_matches_the_elastic_catenary() {
    // Contact wire alone: sag ≈ wL²/(8T) = 0.228 m at T = 22 kN (§4.4). Start straight with the
    // unstrained length that carries 22 kN straight, hang it under gravity by Newton.
    let n = 220;
    let mut s = wire(L, n, T, RHO, EA, 0.0);
    let l0_total: f64 = s.bars.iter().map(|b| b.l0_m).sum();
    for node in 0..s.coords.len() {
        s.load_n[3 * node + 2] = -s.mass_kg[node] * GRAVITY_M_S2;
    }
    // Weight per unstrained length: the lumped masses carry ρ·h with h the strained length.
    let w = RHO * L * GRAVITY_M_S2 / l0_total;
    let u = statics::solve(&s, &vec![0.0; s.dofs()], 1e-5).expect("static solve");
    let fe_sag = -u[3 * (n / 2) + 2];
    let (sag, h) = elastic_catenary_sag(L, l0_total, w, EA);
    assert!(
        (fe_sag / sag - 1.0).abs() < 2e-4,
        "FE sag {fe_sag} vs elastic catenary {sag}"
    );
    let parabola = RHO * GRAVITY_M_S2 * L * L / (8.0 * h);
    assert!(
        (sag / parabola - 1.0).abs() < 5e-3,
        "elastic catenary {sag} vs parabola {parabola}"
    );
    assert!((sag - 0.23).abs() < 0.01, "sag {sag} m");
}

/// Potential energy of the structure at u: strain energy minus work of the constant loads.
fn potential(s: &Structure, u: &[f64]) -> f64 {
    let mut e = 0.0;
    for bar in &s.bars {
        let st = s.bar_state(bar, u);
        let stretch = if st.slack { 0.0 } else { st.l_m - bar.l0_m };
        e += 0.5 * bar.ea_n * stretch * stretch / bar.l0_m;
    }
    for b in &s.bends {
        for axis in 1..3 {
            let k = b.curvature(b.nodes.map(|n| s.coords[n][axis] + u[3 * n + axis]));
            e += 0.5 * b.weight * k * k;
        }
    }
    e - s.load_n.iter().zip(u).map(|(f, x)| f * x).sum::<f64>()
}

#[test]
fn undamped_free_vibration_conserves_energy() {
    // Hang the wire under gravity, lift mid-span by a static 200 N, release, integrate 2 s with
    // average-acceleration Newmark (full Newton). Energy must stay constant to O(Δt²).
    let n = 110;
    let mut s = wire(L, n, T, RHO, EA, EI);
    for node in 0..s.coords.len() {
        s.load_n[3 * node + 2] = -s.mass_kg[node] * GRAVITY_M_S2;
    }
    let hung = statics::solve(&s, &vec![0.0; s.dofs()], 1e-5).unwrap();
    let mut lift = vec![0.0; s.dofs()];
    lift[3 * (n / 2) + 2] = 200.0;
    let mut u = statics::solve(&s, &lift, 1e-5).unwrap();
    let mass: Vec<f64> = (0..s.dofs()).map(|d| s.mass_kg[d / 3]).collect();
    let nm = Newmark {
        beta: 0.25,
        gamma: 0.5,
        dt_s: 1e-3,
    };
    let mut v = vec![0.0; s.dofs()];
    let r0 = s.static_residual(&u);
    let mut a: Vec<f64> = (0..s.dofs())
        .map(|i| if s.fixed[i] { 0.0 } else { -r0[i] / mass[i] })
        .collect();
    let energy = |u: &[f64], v: &[f64]| {
        0.5 * v.iter().zip(&mass).map(|(x, m)| m * x * x).sum::<f64>() + potential(&s, u)
    };
    let e0 = energy(&u, &v);
    let e_vib = e0 - potential(&s, &hung);
    let mut worst = 0.0f64;
    for _ in 0..2000 {
        let (un, vn, an) = (u.clone(), v.clone(), a.clone());
        for _ in 0..30 {
            for i in 0..s.dofs() {
                let (ai, vi) = nm.kinematics(u[i], un[i], vn[i], an[i]);
                a[i] = ai;
                v[i] = vi;
            }
            let mut r = s.static_residual(&u);
            for i in 0..s.dofs() {
                if !s.fixed[i] {
                    r[i] += mass[i] * a[i];
                }
            }
            // 1e-5 N: the round-off floor of forces from absolute positions (EA·ε·x/h ≈ 1e-6 N).
            if r.iter().fold(0.0f64, |m, x| m.max(x.abs())) < 1e-5 {
                break;
            }
            let mut t = s.tangent_triplets(&u);
            t.extend((0..s.dofs()).map(|i| {
                (
                    i,
                    i,
                    if s.fixed[i] {
                        1.0
                    } else {
                        nm.mass_coef() * mass[i]
                    },
                )
            }));
            let k = pcspark_core::dynamics::sparse::SymMatrix::from_triplets(s.dofs(), &t).unwrap();
            Cholesky::new(&k).unwrap().solve_in_place(&mut r);
            for i in 0..s.dofs() {
                u[i] -= r[i];
            }
        }
        worst = worst.max((energy(&u, &v) - e0).abs());
    }
    assert!(e_vib > 1.0, "vibration energy {e_vib} J");
    assert!(
        worst < 1e-3 * e_vib,
        "energy drift {worst:.3e} J of {e_vib:.3e} J"
    );
}
