//! Batched runs ([`Batch`], [`simulate_many`]): every lane's records equal its single run to the
//! bit, whatever the lanes beside it; runs that do not share K_eff are refused by a batch, naming
//! the key, and grouped apart by `simulate_many`.

use pcspark_core::Error;
use pcspark_core::dynamics::config::Stepping;
use pcspark_core::dynamics::sparse::Cholesky;
use pcspark_core::dynamics::{Batch, Config, Model, Run, RunOutput, factor_groups, simulate_many};

/// The 2018 catenary shortened to 5 spans on a coarse mesh and time step (window on span 2).
fn coarse_2018() -> Config {
    let path = format!(
        "{}/../../python/pcspark/data/en50318_2018.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut c = Config::from_toml(&std::fs::read_to_string(path).unwrap()).unwrap();
    c.catenary.spans = Some(5);
    c.simulation.element_length_m = 1.0;
    c.simulation.dt_s = 2e-3;
    c.simulation.evaluation_first_span = 2;
    c.simulation.evaluation_spans = 1;
    c
}

const SPEED_M_S: f64 = 320.0 / 3.6;

/// Five lanes (not a multiple of the four lanes of a solve) that differ in their loads: the
/// irregularity's amplitude (the largest makes the head lose contact), its profile, the uplift.
fn lanes(stepping: Stepping) -> Vec<Config> {
    let mut base = coarse_2018();
    base.simulation.stepping = stepping;
    base.irregularity.wavelength_m = Some(12.0);
    let mut configs: Vec<Config> = [0.0, 2e-3, 8e-3, 0.05, 1e-3]
        .iter()
        .map(|&a| {
            let mut c = base.clone();
            c.irregularity.amplitude_m = a;
            c
        })
        .collect();
    configs[1].irregularity.profile_m = vec![[100.0, 0.0], [130.0, 4e-3], [160.0, 0.0]];
    configs[4].pantograph.static_uplift_n += 30.0;
    configs
}

/// Every f64 of the records, to the bit (Debug prints the shortest form that reads back the
/// same bits, −0 included).
fn assert_bit_identical(batched: &RunOutput, single: &RunOutput, lane: usize) {
    let (a, b) = (format!("{batched:?}"), format!("{single:?}"));
    if a != b {
        let at = a.bytes().zip(b.bytes()).take_while(|(x, y)| x == y).count();
        let from = at.saturating_sub(80);
        panic!(
            "lane {lane} differs from its single run at byte {at}:\n{}\n{}",
            &a[from..(at + 80).min(a.len())],
            &b[from..(at + 80).min(b.len())]
        );
    }
}

fn check_lanes_equal_single_runs(stepping: Stepping) {
    check_models_equal_single_runs(&lanes(stepping));
}

fn check_models_equal_single_runs(configs: &[Config]) {
    let models: Vec<Model> = configs
        .iter()
        .map(|c| Model::new(c, SPEED_M_S).unwrap())
        .collect();
    let refs: Vec<&Model> = models.iter().collect();
    let batched = Batch::new(&refs).unwrap().finish();
    assert_eq!(batched.len(), models.len());
    for (k, (m, out)) in models.iter().zip(batched).enumerate() {
        let out = out.unwrap();
        let single = Run::new(m).unwrap().finish().unwrap();
        assert!(single.time_s.len() > 500, "{} steps", single.time_s.len());
        assert_bit_identical(&out, &single, k);
    }
}

/// The vertical plane (0.5 m elements: 1 100 rows), whose solves substitute four segments of
/// the factor side by side and add their spikes: the four-lane solves of the batch keep every
/// lane's bits.
#[test]
fn vertical_plane_lanes_with_segmented_solves_equal_their_single_runs() {
    let configs: Vec<Config> = lanes(Stepping::OnePass)
        .into_iter()
        .map(|mut c| {
            c.simulation.vertical_plane = true;
            c.simulation.element_length_m = 0.5;
            c
        })
        .collect();
    let model = Model::new(&configs[0], SPEED_M_S).unwrap();
    assert_eq!(Cholesky::new(model.k_eff()).unwrap().segments(), 4);
    check_models_equal_single_runs(&configs);
}

/// One-pass stepping (the default): lanes step in lock-step, with different numbers of
/// updates per step, and one of them loses contact.
#[test]
fn batched_one_pass_lanes_equal_their_single_runs_to_the_bit() {
    let configs = lanes(Stepping::OnePass);
    let m = Model::new(&configs[3], SPEED_M_S).unwrap();
    let out = Run::new(&m).unwrap().finish().unwrap();
    assert!(
        out.gap_m[0].iter().any(|&g| g > 0.0),
        "the 50 mm lane loses contact"
    );
    check_lanes_equal_single_runs(Stepping::OnePass);
}

/// The converged stepping: the lanes iterate each step to the tolerance, some more than others.
#[test]
fn batched_converged_lanes_equal_their_single_runs_to_the_bit() {
    check_lanes_equal_single_runs(Stepping::Converged);
}

/// A batch of runs that do not share K_eff is refused, naming the key that differs (not a load
/// key that differs as well); `simulate_many` groups such runs apart and still gives every run
/// its single result.
#[test]
fn runs_with_another_k_eff_are_refused_by_a_batch_and_grouped_apart() {
    let mut configs = lanes(Stepping::OnePass);
    configs.truncate(3);
    configs[2].catenary.contact_wire.tension_n *= 1.1;
    let models: Vec<Model> = configs
        .iter()
        .map(|c| Model::new(c, SPEED_M_S).unwrap())
        .collect();
    let refs: Vec<&Model> = models.iter().collect();
    match Batch::new(&refs) {
        Err(Error::Config { path, message }) => {
            assert_eq!(path, "catenary.contact_wire.tension_n", "{message}");
            assert!(message.contains("irregularity.amplitude_m"), "{message}");
        }
        other => panic!("expected a configuration error, got {:?}", other.err()),
    }
    assert_eq!(factor_groups(&models), vec![vec![0, 1], vec![2]]);
    let many = simulate_many(&configs, SPEED_M_S).unwrap();
    for (k, (m, out)) in many.iter().enumerate() {
        let single = Run::new(&models[k]).unwrap().finish().unwrap();
        assert_eq!(m.config, configs[k]);
        assert_bit_identical(out, &single, k);
    }
}

/// An invalid entry is named by its index.
#[test]
fn an_invalid_entry_is_named_by_its_index() {
    let mut configs = lanes(Stepping::OnePass);
    configs[1].simulation.dt_s = -1.0;
    let e = simulate_many(&configs[..2], SPEED_M_S).unwrap_err();
    assert!(e.to_string().contains("configs[1].simulation.dt_s"), "{e}");
}
