//! Criterion bench of the exact element pass `Structure::add_dynamic_force` (compact per-bar
//! records) on the 3-D EN 50318:2002 and 2018 models, against a baseline pass kept here (bar
//! records, node coordinates and per-bar constants read separately, every bar a
//! read-modify-write of both its nodes). Baseline and pass run in turn in the same process (the
//! machine is shared); prints µs per pass (best batch) and the median ratio baseline/pass, and
//! the relative difference of the two force vectors.
#![allow(clippy::print_stdout)]

use criterion::{Criterion, criterion_group, criterion_main};
use pcspark_core::dynamics::structure::{BarsBeyond, Structure};
use pcspark_core::dynamics::{Config, Model};
use std::hint::black_box;
use std::time::Instant;

/// The per-bar constants of the baseline pass.
struct BaselineBar {
    geometric_n_m: f64,
    material_excess_n_m3: f64,
    c2: f64,
    c2_per_l2: f64,
}

fn baseline_bars(s: &Structure, c: &[f64]) -> Vec<BaselineBar> {
    s.bars
        .iter()
        .zip(c)
        .map(|(bar, &c)| {
            let st = bar.state(&s.coords[bar.nodes[0]], &s.coords[bar.nodes[1]]);
            let [material, geometric] = bar.tangent_stiffness(&st);
            let l2 = st.l_m * st.l_m;
            BaselineBar {
                geometric_n_m: geometric,
                material_excess_n_m3: (material - geometric) / l2,
                c2: c * c,
                c2_per_l2: c * c / l2,
            }
        })
        .collect()
}

/// The baseline pass: bar records, coordinates and constants read separately.
fn baseline_pass(
    s: &Structure,
    refs: &[BaselineBar],
    u: &[f64],
    v: &[f64],
    beta_s: f64,
    out: &mut [f64],
) -> (usize, f64) {
    let (mut slack, mut rotation2) = (0, 0.0f64);
    for (bar, r) in s.bars.iter().zip(refs) {
        let [a, b] = bar.nodes;
        let (xa, xb) = (s.coords[a], s.coords[b]);
        let d0: [f64; 3] = std::array::from_fn(|i| xb[i] - xa[i]);
        let d: [f64; 3] = std::array::from_fn(|i| d0[i] + u[3 * b + i] - u[3 * a + i]);
        let dv: [f64; 3] = std::array::from_fn(|i| v[3 * b + i] - v[3 * a + i]);
        let st = bar.state_of_chord(&d);
        slack += usize::from(st.slack);
        let dot = d0[0] * st.n[0] + d0[1] * st.n[1] + d0[2] * st.n[2];
        rotation2 = rotation2.max(r.c2 - r.c2_per_l2 * dot * dot);
        let along = r.material_excess_n_m3 * (d0[0] * dv[0] + d0[1] * dv[1] + d0[2] * dv[2]);
        for i in 0..3 {
            let damping = r.geometric_n_m * dv[i] + along * d0[i];
            let f = st.force_n * st.n[i] + beta_s * damping;
            out[3 * a + i] -= f;
            out[3 * b + i] += f;
        }
    }
    let w = |n: usize, axis: usize| {
        let i = 3 * n + axis;
        s.coords[n][axis] + u[i] + beta_s * v[i]
    };
    for c in &s.chords {
        let [a, b] = c.nodes;
        let f = c.stiffness_n_m * (w(b, 2) - w(a, 2));
        out[3 * a + 2] -= f;
        out[3 * b + 2] += f;
    }
    let axes = if s.vertical_only() { 2..3 } else { 1..3 };
    for bend in &s.bends {
        for axis in axes.clone() {
            let m = bend.weight * bend.curvature(bend.nodes.map(|n| w(n, axis)));
            for k in 0..3 {
                out[3 * bend.nodes[k] + axis] += m * bend.coef[k];
            }
        }
    }
    for sp in &s.springs {
        out[sp.dof] += sp.stiffness_n_m * (u[sp.dof] + beta_s * v[sp.dof]);
    }
    (slack, rotation2.max(0.0).sqrt())
}

fn model(file: &str, speed_kmh: f64) -> Model {
    let path = format!(
        "{}/../../python/pcspark/data/{file}",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(path).expect("data file");
    let cfg = Config::from_toml(&text).expect("valid data file");
    Model::new(&cfg, speed_kmh / 3.6).expect("model")
}

/// Displacements of a few mm and velocities of a few cm/s, varying from node to node.
fn state(n: usize) -> (Vec<f64>, Vec<f64>) {
    let u = (0..n).map(|i| 3e-3 * (i as f64 * 0.37).sin()).collect();
    let v = (0..n).map(|i| 5e-2 * (i as f64 * 0.61).cos()).collect();
    (u, v)
}

/// Best time per pass, s, of `rounds` batches of `reps` passes of each of `passes`, run in
/// turn, and the median over the rounds of the ratio of pass 0's time to pass 1's.
fn compare(passes: &mut [&mut dyn FnMut()], rounds: usize, reps: usize) -> (Vec<f64>, f64) {
    let mut best = vec![f64::INFINITY; passes.len()];
    let mut ratios = Vec::new();
    for _ in 0..rounds {
        let times: Vec<f64> = passes
            .iter_mut()
            .map(|pass| {
                let t = Instant::now();
                (0..reps).for_each(|_| pass());
                t.elapsed().as_secs_f64() / reps as f64
            })
            .collect();
        best.iter_mut()
            .zip(&times)
            .for_each(|(b, &t)| *b = b.min(t));
        ratios.push(times[0] / times[1]);
    }
    ratios.sort_by(f64::total_cmp);
    (best, ratios[ratios.len() / 2])
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|a| a * a).sum::<f64>().sqrt()
}

fn element_pass(c: &mut Criterion) {
    let cases = [
        ("2002 3-D", "en50318_2002.toml", 300.0),
        ("2018 3-D", "en50318_2018.toml", 320.0),
    ];
    let mut g = c.benchmark_group("element_pass");
    g.sample_size(20);
    for (name, file, speed_kmh) in cases {
        let m = model(file, speed_kmh);
        let s = &m.catenary.structure;
        let mut rest = s.clone();
        rest.bars.clear();
        let beta = m.config.catenary.damping.beta_s;
        let coef: Vec<f64> = (0..s.bars.len()).map(|i| 0.1 + 1e-4 * i as f64).collect();
        let (refs, baseline_refs) = (s.reference_bars(&coef, None), baseline_bars(s, &coef));
        let (u, v) = state(s.dofs());
        let (mut out_baseline, mut out_pass) = (vec![0.0; s.dofs()], vec![0.0; s.dofs()]);
        let r_baseline = baseline_pass(s, &baseline_refs, &u, &v, beta, &mut out_baseline);
        let r_pass = s.add_dynamic_force(&refs, &u, &v, beta, &mut out_pass, &mut none());
        let diff: Vec<f64> = out_baseline
            .iter()
            .zip(&out_pass)
            .map(|(a, b)| a - b)
            .collect();
        println!(
            "{name}: {} bars, {} bends; |f_pass − f_baseline|/|f_baseline| = {:.1e}; slack {} / {}, \
             rotation {:.6} / {:.6}",
            s.bars.len(),
            s.bends.len(),
            norm(&diff) / norm(&out_baseline),
            r_baseline.0,
            r_pass.0,
            r_baseline.1,
            r_pass.1
        );
        let mut out = vec![vec![0.0; s.dofs()]; 3];
        let [o0, o1, o2] = &mut out[..] else {
            unreachable!()
        };
        let (best, ratio) = compare(
            &mut [
                &mut || {
                    black_box(baseline_pass(s, &baseline_refs, &u, &v, beta, o0));
                },
                &mut || {
                    black_box(s.add_dynamic_force(&refs, &u, &v, beta, o1, &mut none()));
                },
                &mut || {
                    black_box(rest.add_dynamic_force(&[], &u, &v, beta, o2, &mut none()));
                },
            ],
            40,
            20,
        );
        println!(
            "{name}: pass (best) baseline {:.1} µs, pass {:.1} µs (chords, bends, springs {:.1} µs); \
             median ratio baseline/pass {ratio:.2}",
            best[0] * 1e6,
            best[1] * 1e6,
            best[2] * 1e6
        );
        g.bench_function(format!("{name}: element pass"), |bench| {
            bench.iter(|| {
                black_box(s.add_dynamic_force(&refs, &u, &v, beta, &mut out[1], &mut none()))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, element_pass);
criterion_main!(benches);

/// No bar listed beyond a stability bound.
fn none() -> BarsBeyond {
    BarsBeyond::new(f64::INFINITY)
}
