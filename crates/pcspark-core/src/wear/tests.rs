//! Closed-form checks of the energy account.

use super::*;
use crate::spark::aspot::contact_resistance_ohm;
use crate::spark::spots::SpotCountDistribution;
use crate::spark::temperature::critical_count_scale;
use crate::spark::{ContactPair, SparkConstants};
use std::f64::consts::PI;

const SPEED: f64 = 300.0 / 3.6;

fn spark(spots: SpotCountDistribution) -> SparkModel {
    SparkModel::new(ContactPair::paper(), SparkConstants::default(), spots).unwrap()
}

fn reps(count: u64) -> Repetitions {
    Repetitions {
        seed: 11,
        first: 0,
        count,
    }
}

fn series<'a>(dt_s: f64, force: &'a [f64], current: &'a [f64]) -> ArcSeries<'a> {
    ArcSeries {
        start_s: 0.0,
        dt_s,
        speed_m_s: SPEED,
        force_n: force,
        current_a: current,
        gap_m: None,
        position_m: None,
    }
}

/// The energies of a run with its own arcs.
fn with_arcs(
    p: &ArcParameters,
    s: &SparkModel,
    ser: &ArcSeries<'_>,
    r: Repetitions,
) -> ContactEnergies {
    let run = arc::run(p, s, ser, r, None).unwrap();
    let burning: Vec<BurningInterval> = run.events.iter().map(BurningInterval::from).collect();
    energies(&WearParameters::default(), p, s, ser, r, &burning, None).unwrap()
}

/// A force at which no spot of a fixed count `n` boils at `current_a`: n_c = n / 2.
fn quiet_force_n(s: &SparkModel, n: f64, current_a: f64) -> f64 {
    2.0 * critical_count_scale(&s.pair, &s.constants) * current_a * current_a / n
}

#[test]
fn friction_is_mu_f_v_t_at_constant_force() {
    let (f, t, dt) = (120.0, 1.0, 5e-4);
    let force = vec![f; (t / dt) as usize];
    let current = vec![0.0; force.len()];
    let s = spark(SpotCountDistribution::paper());
    let e = with_arcs(
        &ArcParameters::default(),
        &s,
        &series(dt, &force, &current),
        reps(1),
    );
    let w: f64 = e.friction_j.iter().sum();
    let exact = 0.22 * f * SPEED * t;
    assert!((w - exact).abs() < 1e-9 * exact, "{w} vs {exact}");
    assert_eq!(e.joule_j.iter().sum::<f64>(), 0.0);
}

#[test]
fn joule_heat_is_i_rms_squared_r_c_t_for_a_fixed_spot_count() {
    // Ten periods of 50 Hz: the midpoint sum of 2 sin² ψ over whole periods is exact, whatever
    // each repetition's phase; on DC the current is I itself.
    let n = 11;
    let s = spark(SpotCountDistribution::fixed(n).unwrap());
    let (i, t, dt): (f64, f64, f64) = (300.0, 0.2, 5e-4);
    let f = quiet_force_n(&s, n as f64, i);
    let force = vec![f; (t / dt).round() as usize];
    let current = vec![i; force.len()];
    let r_c = contact_resistance_ohm(f, n as f64, 360e6, 0.85, 7e-6 + 2.39e-8);
    let exact = i * i * r_c * t;
    for frequency_hz in [50.0, 0.0] {
        let p = ArcParameters {
            frequency_hz,
            ..Default::default()
        };
        let e = with_arcs(&p, &s, &series(dt, &force, &current), reps(5));
        let w: f64 = e.joule_j.iter().sum();
        assert!(
            (w - exact).abs() < 1e-9 * exact,
            "{frequency_hz} Hz: {w} vs {exact}"
        );
    }
}

#[test]
fn joule_heat_averages_the_cells_spot_counts() {
    // R_c ∝ n^(-1/2) at a given force (eq. 2, 7): the mean over cells and repetitions is
    // E[n^(-1/2)] / 1^(-1/2) times the one-spot resistance, to the sampling error of
    // ~13 000 cells (relative std 0.043 per cell, 4e-4 over the cells).
    let s = spark(SpotCountDistribution::paper());
    let (i, t, dt): (f64, f64, f64) = (300.0, 0.2, 5e-4);
    let f = quiet_force_n(&s, 3.0, i);
    let force = vec![f; (t / dt).round() as usize];
    let current = vec![i; force.len()];
    let p = ArcParameters {
        frequency_hz: 0.0,
        ..Default::default()
    };
    let e = with_arcs(&p, &s, &series(dt, &force, &current), reps(20));
    let w: f64 = e.joule_j.iter().sum();
    let mean_inv_sqrt: f64 = (3..=20).map(|m| s.spots.pmf(m) / (m as f64).sqrt()).sum();
    let exact =
        i * i * contact_resistance_ohm(f, 1.0, 360e6, 0.85, 7e-6 + 2.39e-8) * t * mean_inv_sqrt;
    assert!((w - exact).abs() < 3e-3 * exact, "{w} vs {exact}");
}

#[test]
fn no_joule_heat_while_an_arc_burns() {
    let n = 11;
    let s = spark(SpotCountDistribution::fixed(n).unwrap());
    let (i, dt) = (300.0, 5e-4);
    let force = vec![quiet_force_n(&s, n as f64, i); 400];
    let current = vec![i; 400];
    let (p, ser) = (ArcParameters::default(), series(dt, &force, &current));
    let all = energies(&WearParameters::default(), &p, &s, &ser, reps(2), &[], None).unwrap();
    // Repetition 1 arcs over the first half of the series (a whole number of periods).
    let half = [BurningInterval {
        repetition: 1,
        start_s: 0.0,
        duration_s: 0.1,
    }];
    let cut = energies(
        &WearParameters::default(),
        &p,
        &s,
        &ser,
        reps(2),
        &half,
        None,
    )
    .unwrap();
    let (a, b): (f64, f64) = (all.joule_j.iter().sum(), cut.joule_j.iter().sum());
    assert!((b - 0.75 * a).abs() < 1e-9 * a, "{b} vs 3/4 of {a}");
    let first_half = |e: &ContactEnergies| e.joule_j[..200].iter().sum::<f64>();
    assert!((first_half(&cut) - 0.5 * first_half(&all)).abs() < 1e-9 * a);
    assert_eq!(all.friction_j, cut.friction_j);
}

#[test]
fn the_cells_that_ignite_contact_arcs_are_those_with_at_most_n_c_spots() {
    // A force and current at which about half the cells boil: every contact arc ignites in a
    // cell whose count, drawn from the stream the Joule heat uses, is at most n_c.
    let s = spark(SpotCountDistribution::paper());
    let i = 300.0;
    let scale = critical_count_scale(&s.pair, &s.constants);
    let f = scale * i * i / 11.5;
    let force = vec![f; 400];
    let current = vec![i; 400];
    let p = ArcParameters {
        frequency_hz: 0.0,
        ..Default::default()
    };
    let ser = series(5e-4, &force, &current);
    let r = reps(4);
    let run = arc::run(&p, &s, &ser, r, None).unwrap();
    let plan = arc::plan(&p, &s, &ser, r).unwrap();
    assert!(run.events.len() > 10);
    for e in &run.events {
        let tau = e.start_s + 0.5 * plan.step_s();
        let mut cells = plan.cells(r.seed, e.repetition);
        let n = s.spots.quantile(cells.uniform(plan.cell_at(tau)));
        assert!(n as f64 <= 11.5, "arc in a cell of {n} spots");
    }
}

#[test]
fn energies_converge_as_the_dynamics_step_shrinks() {
    // The same smooth force, with contact losses, sampled at 1, 0.5 and 0.25 ms.
    let go = |dt: f64| {
        let k = (1.0 / dt) as usize;
        let force: Vec<f64> = (0..k)
            .map(|j| {
                let t = j as f64 * dt;
                90.0 + 70.0 * (2.0 * PI * 1.7 * t).sin() + 25.0 * (2.0 * PI * 6.3 * t).sin()
            })
            .collect();
        let current = vec![300.0; k];
        let s = spark(SpotCountDistribution::paper());
        let e = with_arcs(
            &ArcParameters::default(),
            &s,
            &series(dt, &force, &current),
            reps(50),
        );
        (
            e.friction_j.iter().sum::<f64>(),
            e.joule_j.iter().sum::<f64>(),
        )
    };
    let (a, b, c) = (go(1e-3), go(5e-4), go(2.5e-4));
    for (name, x, y, z) in [("friction", a.0, b.0, c.0), ("joule", a.1, b.1, c.1)] {
        assert!(z > 0.0, "{name}");
        assert!((y - z).abs() < 0.02 * z, "{name}: {y} vs {z}");
        assert!((x - z).abs() < 0.05 * z, "{name}: {x} vs {z}");
    }
}

#[test]
fn same_bits_whatever_the_thread_count() {
    let k = 4000;
    let force: Vec<f64> = (0..k)
        .map(|j| 60.0 + 70.0 * (j as f64 * 0.01).sin())
        .collect();
    let current = vec![300.0; k];
    let s = spark(SpotCountDistribution::paper());
    let ser = series(5e-4, &force, &current);
    let go = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| with_arcs(&ArcParameters::default(), &s, &ser, reps(40)))
    };
    let one = go(1);
    assert!(one.joule_j.iter().sum::<f64>() > 0.0);
    assert_eq!(one, go(2));
    assert_eq!(one, go(3));
}

#[test]
fn bad_input_is_rejected_naming_the_parameter() {
    let force = vec![100.0; 10];
    let current = vec![300.0; 10];
    let s = spark(SpotCountDistribution::paper());
    let (p, ser) = (ArcParameters::default(), series(5e-4, &force, &current));
    let err = |w: &WearParameters, arcs: &[BurningInterval]| {
        energies(w, &p, &s, &ser, reps(2), arcs, None)
            .unwrap_err()
            .to_string()
    };
    let ok = WearParameters::default();
    let slippery = WearParameters {
        friction_coefficient: -0.1,
    };
    assert!(err(&slippery, &[]).contains("friction_coefficient"));
    let arc = |repetition, start_s, duration_s| BurningInterval {
        repetition,
        start_s,
        duration_s,
    };
    assert!(err(&ok, &[arc(2, 0.0, 1e-3)]).contains("arcs.repetition[0]"));
    assert!(err(&ok, &[arc(0, 0.0, 1e-3), arc(1, f64::NAN, 1e-3)]).contains("arcs.start_s[1]"));
    assert!(err(&ok, &[arc(0, 0.0, 1.0)]).contains("arcs.duration_s[0]"));
    // The arc model's sum of steps may pass the run's duration by rounding.
    assert!(
        energies(
            &ok,
            &p,
            &s,
            &ser,
            reps(1),
            &[arc(0, 0.0, 5e-3 + 1e-15)],
            None
        )
        .is_ok()
    );
    let short = vec![300.0; 9];
    let bad = series(5e-4, &force, &short);
    let e = energies(&ok, &p, &s, &bad, reps(1), &[], None).unwrap_err();
    assert!(e.to_string().contains("current_a"));
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        /// Any finite series: the energies are finite and non-negative, and friction is at
        /// most μ_f·max(F)·v·T.
        #[test]
        fn energies_are_finite_and_bounded(
            samples in proptest::collection::vec((-100.0f64..500.0, -2e-3f64..3e-2, 0.0f64..1500.0), 2..200),
            dt in 1e-4f64..2e-3,
            speed in 1.0f64..120.0,
            frequency in prop_oneof![Just(0.0), Just(16.7), Just(50.0)],
        ) {
            let force: Vec<f64> = samples.iter().map(|s| s.0).collect();
            let gap: Vec<f64> = samples.iter().map(|s| if s.0 > 0.0 { -s.1.abs() } else { s.1.abs() }).collect();
            let current: Vec<f64> = samples.iter().map(|s| s.2).collect();
            let ser = ArcSeries { speed_m_s: speed, gap_m: Some(&gap), ..series(dt, &force, &current) };
            let p = ArcParameters { frequency_hz: frequency, ..Default::default() };
            let e = with_arcs(&p, &spark(SpotCountDistribution::paper()), &ser, reps(3));
            prop_assert!(e.friction_j.iter().chain(&e.joule_j).all(|v| v.is_finite() && *v >= 0.0));
            let bound = 0.22 * force.iter().cloned().fold(0.0, f64::max) * speed * ser.duration_s();
            prop_assert!(e.friction_j.iter().sum::<f64>() <= bound * (1.0 + 1e-9) + 1e-12);
        }
    }
}
