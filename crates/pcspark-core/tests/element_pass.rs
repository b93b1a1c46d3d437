//! The exact element pass `Structure::add_dynamic_force` (compact per-bar
//! records, streaming loops over the wires' chains of elements) against a straightforward
//! evaluation by other code paths: the internal force `add_internal_force` at X + u plus the
//! damping product β·K₀·v from `add_tangent_product` with the tangent blocks at X, and the
//! stability measure max c·sin φ from the bars' directions, on random displacements and
//! velocities, for a 3-D and a vertical-plane catenary and for the 3-D one with its bars in
//! reverse order and each bar's nodes swapped (no chains: every bar and stencil is taken on
//! its own). About 0.1 s.

use pcspark_core::dynamics::Config;
use pcspark_core::dynamics::catenary::Catenary;
use pcspark_core::dynamics::structure::{BarsBeyond, Structure};
use pcspark_core::random::Stream;

/// The 2018 reference catenary, 3 spans.
fn catenary(vertical_plane: bool) -> Structure {
    let path = format!(
        "{}/../../python/pcspark/data/en50318_2018.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut c = Config::from_toml(&std::fs::read_to_string(path).unwrap()).unwrap();
    c.catenary.spans = Some(3);
    let cat = Catenary::build(&c.catenary, c.simulation.element_length_m).unwrap();
    let cat = if vertical_plane {
        cat.into_vertical_plane()
    } else {
        cat
    };
    cat.structure
}

/// `n` values uniform in ±`amplitude`.
fn random(seed: u64, n: usize, amplitude: f64) -> Vec<f64> {
    let s = Stream::new(seed, 0);
    (0..n as u64)
        .map(|i| amplitude * (2.0 * s.uniform_at(i) - 1.0))
        .collect()
}

fn norm(x: &[f64]) -> f64 {
    x.iter().map(|a| a * a).sum::<f64>().sqrt()
}

/// Per bar c·sin φ, sin φ = |n × n_r|, from the bars' states at X + u_r and X + u.
fn rotations(s: &Structure, u: &[f64], u_r: &[f64], c: &[f64]) -> Vec<f64> {
    s.bars
        .iter()
        .zip(c)
        .map(|(bar, &c)| {
            let n0 = s.bar_state(bar, u_r).n;
            let n = s.bar_state(bar, u).n;
            let cross = [
                n[1] * n0[2] - n[2] * n0[1],
                n[2] * n0[0] - n[0] * n0[2],
                n[0] * n0[1] - n[1] * n0[0],
            ];
            c * norm(&cross)
        })
        .collect()
}

/// Relative difference of the pass and the reference, and the slack count, over `cases`
/// random states (displacements up to 20 mm, velocities up to 0.5 m/s: some droppers slack),
/// with the stability measure's directions at the reference state and at a displaced state
/// (as in wind: the forces are the same, the rotations measured from the displaced bars).
fn check(s: &Structure, cases: u64) {
    let n = s.dofs();
    let zero = vec![0.0; n];
    let displaced = random(7, n, 0.05);
    for u_r in [&zero, &displaced] {
        check_with_stability_at(s, cases, u_r);
    }
}

fn check_with_stability_at(s: &Structure, cases: u64, u_r: &[f64]) {
    let n = s.dofs();
    let zero = vec![0.0; n];
    let blocks = s.tangent_blocks(&zero);
    let beta_s = 1e-4;
    let c: Vec<f64> = random(99, s.bars.len(), 1.0)
        .iter()
        .map(|c| c.abs())
        .collect();
    let at_rest = u_r.iter().all(|&x| x == 0.0);
    let refs = s.reference_bars(&c, (!at_rest).then_some(u_r));
    let mut slack_seen = 0;
    for case in 0..cases {
        let u = random(2 * case, n, 0.02);
        let v = random(2 * case + 1, n, 0.5);
        let start = random(1000 + case, n, 50.0);
        let per_bar = rotations(s, &u, u_r, &c);
        let rotation_reference = per_bar.iter().copied().fold(0.0, f64::max);
        // The bars beyond a limit, as the one-pass step iterates them (none at the limit's
        // edge: the random c keep every bar away from it), listed by the pass and by the scan.
        let limit = 0.5 * rotation_reference;
        let expected: Vec<u32> = (0..per_bar.len() as u32)
            .filter(|&i| per_bar[i as usize] >= limit)
            .collect();
        assert!(!expected.is_empty());
        let mut pass = start.clone();
        let mut listed = BarsBeyond::new(limit);
        let (slack, rotation) = s.add_dynamic_force(&refs, &u, &v, beta_s, &mut pass, &mut listed);
        assert_eq!(
            listed.bars, expected,
            "case {case}: bars beyond {limit} in the pass"
        );
        let mut reference = start.clone();
        let slack_reference = s.add_internal_force(&u, &mut reference);
        s.add_tangent_product(&blocks, |i| v[i], beta_s, &mut reference);
        let diff: Vec<f64> = pass.iter().zip(&reference).map(|(a, b)| a - b).collect();
        let error = norm(&diff) / norm(&reference);
        assert!(
            error < 1e-12,
            "case {case}: relative difference {error:.2e}"
        );
        assert_eq!(slack, slack_reference, "case {case}: slack bars");
        // The pass takes c·sin φ as √(c² − (c·n_r·n)²), which loses small angles to
        // cancellation: an absolute error of about 2ε·c²/(c·sin φ), c ≤ 1 here. It matters in
        // the vertical plane, whose droppers only turn as far as their ends' vertical motion
        // tilts them (c·sin φ ≈ 10⁻⁶).
        let cancellation = 4.0 * f64::EPSILON / rotation_reference;
        assert!(
            (rotation - rotation_reference).abs()
                < 1e-9 * rotation_reference.max(1e-3) + cancellation,
            "case {case}: rotation measure {rotation} vs {rotation_reference}"
        );
        let mut beyond = BarsBeyond::new(limit);
        s.bars_beyond(&refs, &u, &mut beyond);
        assert_eq!(beyond.bars, expected, "case {case}: bars beyond {limit}");
        slack_seen += slack;
    }
    assert!(slack_seen > 0, "the states slacken some droppers");
}

#[test]
fn element_pass_equals_the_reference_evaluation_in_3d() {
    check(&catenary(false), 4);
}

#[test]
fn element_pass_equals_the_reference_evaluation_in_the_vertical_plane() {
    let s = catenary(true);
    assert!(!s.chords.is_empty() && s.bars.iter().all(|b| b.tension_only));
    check(&s, 4);
}

#[test]
fn element_pass_without_chains_equals_the_reference_evaluation() {
    let mut s = catenary(false);
    s.bars.reverse();
    s.bars.iter_mut().for_each(|b| b.nodes.reverse());
    s.bends.reverse();
    check(&s, 2);
}
