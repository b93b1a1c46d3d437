//! The set-up of a [`super::Model`]: the checks of speed and time step, the run's duration, the
//! monitored nodes, the pressed initial state and the system matrices (K_eff).

use crate::check;
use crate::dynamics::aero::AeroLoad;
use crate::dynamics::catenary::Catenary;
use crate::dynamics::config::Config;
use crate::dynamics::integrator::Newmark;
use crate::dynamics::irregularity;
use crate::dynamics::pantograph::Pantograph;
use crate::dynamics::sparse::SymMatrix;
use crate::dynamics::statics::{self, add_fixed_diagonal};
use crate::error::{Error, Result};
use crate::limits;

/// Steps per period of the head on the penalty spring, √(k_s/m_head)/2π, at least.
const STEPS_PER_CONTACT_PERIOD: f64 = 20.0;

/// Nodes of the contact wire in running nearest to the supports and mid-spans of the
/// evaluation window (in wind).
pub(super) fn monitor_nodes(config: &Config, catenary: &Catenary) -> Vec<usize> {
    let s = &catenary.structure;
    monitor_positions_m(config)
        .into_iter()
        .map(|x| {
            *catenary.contact_wires[catenary.running_wire(x)]
                .iter()
                .min_by(|&&a, &&b| {
                    (s.coords[a][0] - x)
                        .abs()
                        .total_cmp(&(s.coords[b][0] - x).abs())
                })
                .expect("a wire has nodes")
        })
        .collect()
}

/// The supports and mid-spans of the evaluation window, in order along the line, m: the points
/// whose displacements a run in wind records (none in calm air).
pub(crate) fn monitor_positions_m(config: &Config) -> Vec<f64> {
    if !config.wind.as_ref().is_some_and(|w| w.active()) {
        return Vec::new();
    }
    let (first, spans) = (
        config.simulation.evaluation_first_span,
        config.simulation.evaluation_spans,
    );
    let line = config.line_geometry();
    (0..=2 * spans)
        .map(|k| line.x_at(first as f64 + 0.5 * k as f64))
        .collect()
}

/// Initial state: the catenary in static equilibrium under the uplift of every pantograph at
/// its start position and the mean wind load `wind_n` (nonlinear static solve from the calm
/// shape-found state, droppers keeping their calm lengths), so that the run starts without an
/// impulsive load; each head at the pressed wire height plus the penetration F/k_s.
pub(super) fn pressed_start(
    config: &Config,
    catenary: &Catenary,
    pantographs: &[Pantograph],
    wind_n: Option<&[f64]>,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let s = &catenary.structure;
    let (start, _) = config.travel_m();
    let zero = vec![0.0; s.dofs()];
    let mut extra = wind_n.map_or_else(|| vec![0.0; s.dofs()], <[f64]>::to_vec);
    let running = |x: f64| catenary.running_wire(x);
    for p in pantographs {
        let x = start - p.offset_m;
        let (_, nodes, w) = catenary.contact_point(running(x), &zero, x);
        for k in 0..2 {
            extra[s.dof(nodes[k], 2)] += p.uplift_n * w[k];
        }
    }
    let u = statics::solve(s, &extra, 1e-4)?;
    let heads = pantographs
        .iter()
        .map(|p| {
            let x = start - p.offset_m;
            catenary.contact_point(running(x), &u, x).0
                + irregularity::height_m(&config.irregularity, x)
                + p.uplift_n / config.contact.stiffness_n_m
        })
        .collect();
    Ok((u, heads))
}

/// The train must run below the contact wires' (slowest) wave speed √(T/ρ), and fast enough
/// that the run takes at most [`limits::MAX_DYNAMICS_STEPS`] time steps.
pub(super) fn check_speed(config: &Config, speed_m_s: f64) -> Result<()> {
    let c = config
        .sections()
        .iter()
        .map(|s| s.contact_wave_speed_m_s())
        .fold(f64::INFINITY, f64::min);
    let (start, end) = config.travel_m();
    let last_offset = *config.train.pantograph_offsets_m.last().unwrap_or(&0.0);
    let distance_m = end - (start - last_offset);
    let dt_s = config.simulation.dt_s;
    let v_min = distance_m / (limits::MAX_DYNAMICS_STEPS * dt_s);
    if v_min >= c {
        return limits::size(
            "simulation.dt_s",
            dt_s,
            "s",
            "time steps",
            distance_m / (c * dt_s),
            limits::MAX_DYNAMICS_STEPS,
        );
    }
    if !(speed_m_s >= v_min && speed_m_s < c) {
        return Err(Error::out_of_range(
            "speed_kmh",
            speed_m_s * 3.6,
            format!(
                "[{:.4}, {:.1}) (below the contact-wire wave speed, and at most {:e} time steps of simulation.dt_s)",
                v_min * 3.6,
                c * 3.6,
                limits::MAX_DYNAMICS_STEPS
            ),
            "km/h",
        ));
    }
    Ok(())
}

/// The time step must resolve the head bouncing on the penalty spring.
pub(super) fn check_time_step(config: &Config) -> Result<()> {
    let f_contact = (config.contact.stiffness_n_m / config.pantograph.masses_kg[0]).sqrt()
        / (2.0 * std::f64::consts::PI);
    let dt_max = 1.0 / (STEPS_PER_CONTACT_PERIOD * f_contact);
    check::within(
        "simulation.dt_s (for the penalty stiffness contact.stiffness_n_m)",
        config.simulation.dt_s,
        1e-7,
        dt_max,
        "s",
    )?;
    Ok(())
}

/// K_eff = M/(β·Δt²) + γ/(β·Δt)·C + K_t with C the Rayleigh damping α·M + β·K₀ of the catenary,
/// the pantograph dampers and the mean wind's aerodynamic damping (`aero`); K_t = K₀ (the
/// tangent at the static state) unless `k_state` gives the catenary displacements to take the
/// tangent at.
#[allow(clippy::too_many_arguments)]
pub(super) fn system_matrices(
    c: &Catenary,
    pantographs: &[Pantograph],
    mass_kg: &[f64],
    fixed: &[bool],
    config: &Config,
    nm: Newmark,
    k_state: Option<&[f64]>,
    aero: Option<&AeroLoad>,
) -> Result<SymMatrix> {
    let dofs = fixed.len();
    let s = &c.structure;
    let (alpha, beta) = (
        config.catenary.damping.alpha_1_s,
        config.catenary.damping.beta_s,
    );
    let k_cat = s.tangent_triplets(&vec![0.0; s.dofs()]);
    let mut k0 = match k_state {
        Some(u) => s.tangent_triplets(u),
        None => k_cat.clone(),
    };
    let mut damp: Vec<(usize, usize, f64)> =
        k_cat.iter().map(|&(i, j, v)| (i, j, beta * v)).collect();
    damp.extend(
        (0..s.dofs())
            .filter(|&i| !s.fixed[i])
            .map(|i| (i, i, alpha * mass_kg[i])),
    );
    for p in pantographs {
        k0.extend(p.chain_triplets(&p.stiffness_n_m));
        damp.extend(p.chain_triplets(&p.damping_n_s_m));
    }
    if let Some(a) = aero {
        damp.extend(
            a.damping_triplets()
                .into_iter()
                .filter(|&(i, j, _)| !fixed[i] && !fixed[j]),
        );
    }
    let mut keff: Vec<(usize, usize, f64)> = k0;
    keff.extend(damp.iter().map(|&(i, j, v)| (i, j, nm.damping_coef() * v)));
    keff.extend((0..dofs).map(|i| (i, i, nm.mass_coef() * mass_kg[i])));
    add_fixed_diagonal(fixed, &mut keff);
    keff.retain(|&(i, j, _)| fixed[i] == fixed[j]);
    SymMatrix::from_triplets(dofs, &keff)
}
