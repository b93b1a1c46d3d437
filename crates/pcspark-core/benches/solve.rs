//! Criterion bench of the K_eff solve: faer's simplicial LLᵀ with its AMD ordering (the
//! baseline) against [`Cholesky`] (decoupled DOFs apart, RCM envelope, band passes), on the real K_eff of three EN 50318 models, in the same process.
//! Prints nnz(L) per ordering and the solve-time ratio.
#![allow(clippy::print_stdout)]

use criterion::{Criterion, criterion_group, criterion_main};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{
    self, CholeskySymbolicParams, SymbolicCholesky, SymmetricOrdering,
};
use faer::{Conj, MatMut, Par, Side, perm::PermRef};
use pcspark_core::dynamics::sparse::{Cholesky, LANES, SymMatrix};
use pcspark_core::dynamics::{Config, Model};
use std::hint::black_box;
use std::time::Instant;

/// faer's simplicial LLᵀ, the baseline.
struct FaerLlt {
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    buffer: MemBuffer,
}

impl FaerLlt {
    fn new(a: &SymMatrix, ordering: SymmetricOrdering<'_, usize>) -> FaerLlt {
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SIMPLICIAL,
            ..Default::default()
        };
        let m = a.as_faer();
        let symbolic =
            cholesky::factorize_symbolic_cholesky(m.symbolic(), Side::Lower, ordering, params)
                .expect("symbolic factorisation");
        let scratch = symbolic
            .factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default())
            .or(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
        let mut values = vec![0.0; symbolic.len_val()];
        let mut buffer = MemBuffer::new(scratch);
        symbolic
            .factorize_numeric_llt(
                &mut values,
                m,
                Side::Lower,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut buffer),
                Default::default(),
            )
            .expect("SPD");
        FaerLlt {
            symbolic,
            values,
            buffer,
        }
    }

    fn solve_in_place(&mut self, b: &mut [f64]) {
        let n = b.len();
        cholesky::LltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(b, n, 1),
            Par::Seq,
            MemStack::new(&mut self.buffer),
        );
    }
}

/// nnz(L) (diagonal included) of faer's simplicial factor in the elimination order of `chol`
/// (the decoupled DOFs last).
fn nnz_l_in_order(a: &SymMatrix, chol: &Cholesky) -> usize {
    let n = a.n();
    let mut fwd: Vec<usize> = chol
        .elimination_order()
        .iter()
        .map(|&i| i as usize)
        .collect();
    let mut in_order = vec![false; n];
    fwd.iter().for_each(|&i| in_order[i] = true);
    fwd.extend((0..n).filter(|&i| !in_order[i]));
    let mut inv = vec![0; n];
    fwd.iter().enumerate().for_each(|(k, &i)| inv[i] = k);
    let perm = PermRef::new_checked(&fwd, &inv, n);
    FaerLlt::new(a, SymmetricOrdering::Custom(perm))
        .values
        .len()
}

fn model(file: &str, speed_kmh: f64, vertical_plane: bool) -> Model {
    let path = format!(
        "{}/../../python/pcspark/data/{file}",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut text = std::fs::read_to_string(path).expect("data file");
    if vertical_plane {
        text = text.replace("[simulation]\n", "[simulation]\nvertical_plane = true\n");
    }
    let cfg = Config::from_toml(&text).expect("valid data file");
    Model::new(&cfg, speed_kmh / 3.6).expect("model")
}

/// Mean time of one solve, s, over a batch of `reps` solves of `rhs` (copied each time).
fn time_batch(rhs: &[f64], b: &mut [f64], reps: usize, solve: &mut dyn FnMut(&mut [f64])) -> f64 {
    let t = Instant::now();
    for _ in 0..reps {
        b.copy_from_slice(rhs);
        solve(black_box(b));
    }
    t.elapsed().as_secs_f64() / reps as f64
}

/// Batches of a baseline solve and a candidate in turn (the machine is shared: its load
/// drifts): the best time of each and the median of the per-pair ratios baseline/candidate.
fn compare(
    rhs: &[f64],
    baseline: &mut dyn FnMut(&mut [f64]),
    candidate: &mut dyn FnMut(&mut [f64]),
) -> (f64, f64, f64) {
    let mut b = rhs.to_vec();
    let (mut best_a, mut best_b, mut ratios) = (f64::INFINITY, f64::INFINITY, Vec::new());
    for _ in 0..60 {
        let t_a = time_batch(rhs, &mut b, 20, baseline);
        let t_b = time_batch(rhs, &mut b, 20, candidate);
        best_a = best_a.min(t_a);
        best_b = best_b.min(t_b);
        ratios.push(t_a / t_b);
    }
    ratios.sort_by(f64::total_cmp);
    (best_a, best_b, ratios[ratios.len() / 2])
}

fn solve(c: &mut Criterion) {
    let cases = [
        ("2002 3-D", "en50318_2002.toml", 300.0, false),
        ("2018 3-D", "en50318_2018.toml", 320.0, false),
        ("2002 vertical plane", "en50318_2002.toml", 300.0, true),
    ];
    let mut g = c.benchmark_group("solve");
    g.sample_size(20);
    for (name, file, speed_kmh, vertical) in cases {
        let m = model(file, speed_kmh, vertical);
        let k = m.k_eff();
        let n = k.n();
        let mut faer = FaerLlt::new(k, SymmetricOrdering::Amd);
        let t = Instant::now();
        let mut chol = Cholesky::new(k).expect("SPD");
        let factor_s = t.elapsed().as_secs_f64();
        let rhs: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        println!(
            "{name}: {n} DOFs, {} coupled; nnz(L) faer AMD {}, faer in RCM order {}, \
             RCM envelope {} (+ {} diagonal), passes in {} segment(s) side by side; \
             factorisation {:.1} ms",
            chol.coupled(),
            faer.values.len(),
            nnz_l_in_order(k, &chol),
            chol.envelope_len(),
            chol.coupled(),
            chol.segments(),
            factor_s * 1e3
        );
        let (faer_s, chol_s, ratio) = compare(&rhs, &mut |b| faer.solve_in_place(b), &mut |b| {
            chol.solve_in_place(b)
        });
        println!(
            "{name}: solve (best) faer {:.1} µs, envelope {:.1} µs; median ratio {ratio:.2}",
            faer_s * 1e6,
            chol_s * 1e6,
        );
        // Four right-hand sides side by side (the contact's columns) against four solves.
        let mut lanes = [(); LANES].map(|_| rhs.clone());
        let chol_cell = std::cell::RefCell::new(&mut chol);
        let (four, side_by_side, ratio) = compare(
            &rhs,
            &mut |b| (0..LANES).for_each(|_| chol_cell.borrow_mut().solve_in_place(b)),
            &mut |b| {
                let [l0, l1, l2, l3] = &mut lanes;
                l0.copy_from_slice(b);
                chol_cell
                    .borrow_mut()
                    .solve_lanes_in_place([l0, l1, l2, l3]);
            },
        );
        println!(
            "{name}: {LANES} right-hand sides (best) one by one {:.1} µs, side by side {:.1} µs; \
             median ratio {ratio:.2}",
            four * 1e6,
            side_by_side * 1e6,
        );
        let mut b = rhs.clone();
        g.bench_function(format!("{name}: faer simplicial AMD"), |bench| {
            bench.iter(|| {
                b.copy_from_slice(&rhs);
                faer.solve_in_place(black_box(&mut b));
            })
        });
        g.bench_function(format!("{name}: envelope RCM"), |bench| {
            bench.iter(|| {
                b.copy_from_slice(&rhs);
                chol.solve_in_place(black_box(&mut b));
            })
        });
    }
    g.finish();
}

criterion_group!(benches, solve);
criterion_main!(benches);
