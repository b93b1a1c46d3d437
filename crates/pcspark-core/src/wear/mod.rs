//! The energies dissipated at a contact point, which wear the contact wire and the strip
//! (docs/wear.md): friction work, Joule heat in the contact, and (from the arc model's events)
//! arc energy.
//!
//! Both are integrated on the arc model's own time step over the same resampled series
//! ([`crate::arc::burn::Plan`]), so that they converge as the dynamics step shrinks:
//!
//! - **Friction.** W_f = μ_f ∫ F·v dt while the strip presses on the wire (μ_f the friction
//!   coefficient, F the contact force, v the sliding speed).
//! - **Joule heat in the contact.** W_J = ∫ i(t)² R_c(t) dt while the strip presses on the wire
//!   and no arc burns (an arc's heat is its own energy, E = ∫ u_arc |i| dt): i the arc model's
//!   instantaneous current (I·√2·sin ψ on AC, with the repetition's phase), R_c = (ρ1 + ρ2)/(4 n a)
//!   the constriction resistance of n parallel a-spots of the paper's contact model (eq. 1–2,
//!   radius from eq. 7–8, [`crate::spark::aspot::contact_resistance_ohm`]), n the a-spot count of
//!   the renewal cell under the strip, drawn from the same stream as the arc model draws it (the
//!   cell that boils in the arc model, u < P(n ≤ n_c), is the cell whose n is at most n_c).
//!
//! Energies are returned per sample interval of the series (the same bins as the series'
//! positions), friction the same in every repetition, Joule heat the mean over the repetitions.

use crate::arc::{self, ArcEvent, ArcParameters, ArcSeries, burn::Plan};
use crate::check;
use crate::error::{Error, Result};
use crate::spark::aspot::contact_resistance_ohm;
use crate::spark::rate::{Repetitions, SparkModel, in_pool};
use rayon::prelude::*;

/// Parameters of the energy account (sources in docs/wear.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WearParameters {
    /// Friction coefficient μ_f of strip on wire, dimensionless (He et al., Wear 215 (1998):
    /// 0.20–0.24 for copper on copper–carbon composite, 0.38 copper on copper; default 0.22).
    pub friction_coefficient: f64,
}

impl Default for WearParameters {
    fn default() -> Self {
        WearParameters {
            friction_coefficient: 0.22,
        }
    }
}

impl WearParameters {
    /// Check every parameter.
    pub fn validate(&self) -> Result<()> {
        check::within(
            "friction_coefficient",
            self.friction_coefficient,
            0.0,
            2.0,
            "-",
        )?;
        Ok(())
    }
}

/// When an arc burned: the arc model's event as the energy account needs it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BurningInterval {
    /// Repetition index of the event.
    pub repetition: u64,
    /// Ignition time, s.
    pub start_s: f64,
    /// Burning time, s.
    pub duration_s: f64,
}

impl From<&ArcEvent> for BurningInterval {
    fn from(e: &ArcEvent) -> Self {
        BurningInterval {
            repetition: e.repetition,
            start_s: e.start_s,
            duration_s: e.duration_s,
        }
    }
}

/// Friction work and Joule heat per sample interval of the series.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactEnergies {
    /// W_f in the interval [k, k+1) of each sample k (the last sample holds the rest), J.
    pub friction_j: Vec<f64>,
    /// W_J in each interval, mean over the repetitions, J.
    pub joule_j: Vec<f64>,
    /// Duration of the series, s.
    pub duration_s: f64,
    /// Sliding distance, m.
    pub distance_m: f64,
}

/// Repetitions whose Joule heat is integrated side by side before being summed in order.
const BATCH: u64 = 32;

/// The friction work and Joule heat of `series` (the arc model's series and parameters, the
/// spark model's contact pair and a-spot count distribution), for the repetitions `reps` whose
/// arcs burned over `arcs` (the events of [`arc::run`] with the same inputs), on `n_threads`
/// threads (None: rayon's global pool); the same bits for any thread count.
pub fn energies(
    wear: &WearParameters,
    params: &ArcParameters,
    spark: &SparkModel,
    series: &ArcSeries<'_>,
    reps: Repetitions,
    arcs: &[BurningInterval],
    n_threads: Option<usize>,
) -> Result<ContactEnergies> {
    wear.validate()?;
    let plan = arc::plan(params, spark, series, reps)?;
    let burning = burning_steps(&plan, series, reps, arcs)?;
    let friction_j = friction(&plan, series, wear.friction_coefficient);
    let joule_j = in_pool(n_threads, || {
        mean_joule(&plan, spark, series, reps, &burning)
    })?;
    Ok(ContactEnergies {
        friction_j,
        joule_j,
        duration_s: series.duration_s(),
        distance_m: series.speed_m_s * series.duration_s(),
    })
}

/// W_f = μ_f F v h per arc step while pressed, summed per sample interval, J.
fn friction(plan: &Plan<'_>, series: &ArcSeries<'_>, mu_f: f64) -> Vec<f64> {
    let mut out = vec![0.0; series.force_n.len()];
    let h = plan.step_s();
    for j in 0..plan.steps() {
        let tau = (j as f64 + 0.5) * h;
        let s = plan.sample(tau);
        if s.contact && s.force_n > 0.0 {
            out[plan.interval(tau)] += mu_f * s.force_n * series.speed_m_s * h;
        }
    }
    out
}

/// The arc steps [j0, j1) during which the arcs burn, as (repetition, j0, j1) sorted by
/// repetition and then by step, after checking every interval (one entry per arc: no
/// allocation per repetition).
fn burning_steps(
    plan: &Plan<'_>,
    series: &ArcSeries<'_>,
    reps: Repetitions,
    arcs: &[BurningInterval],
) -> Result<Vec<(u64, usize, usize)>> {
    let mut out = Vec::with_capacity(arcs.len());
    let h = plan.step_s();
    let end_s = series.start_s + series.duration_s();
    for (e, a) in arcs.iter().enumerate() {
        let name = |n: &str| format!("arcs.{n}[{e}]");
        let last = reps.first + reps.count - 1;
        if !(reps.first..=last).contains(&a.repetition) {
            return Err(Error::out_of_range(
                name("repetition"),
                a.repetition as f64,
                format!("[{}, {last}] (the run's repetitions)", reps.first),
                "-",
            ));
        }
        // Within the run, to the rounding of a sum of arc steps (half a step).
        check::within(&name("start_s"), a.start_s, series.start_s, end_s, "s")?;
        let longest = series.duration_s() + 0.5 * h;
        check::within(&name("duration_s"), a.duration_s, 0.0, longest, "s")?;
        let j0 = ((a.start_s - series.start_s) / h).round() as usize;
        let j1 = (j0 + (a.duration_s / h).round() as usize).min(plan.steps());
        out.push((a.repetition, j0, j1));
    }
    out.sort_unstable();
    Ok(out)
}

/// W_J of every repetition, summed in repetition order over batches run side by side, over
/// the repetitions: the mean per sample interval, J.
fn mean_joule(
    plan: &Plan<'_>,
    spark: &SparkModel,
    series: &ArcSeries<'_>,
    reps: Repetitions,
    burning: &[(u64, usize, usize)],
) -> Vec<f64> {
    let mut total = vec![0.0; series.force_n.len()];
    for batch in (0..reps.count).step_by(BATCH as usize) {
        let part: Vec<Vec<f64>> = (batch..(batch + BATCH).min(reps.count))
            .into_par_iter()
            .map(|r| {
                joule(
                    plan,
                    spark,
                    series,
                    reps.seed,
                    reps.first + r,
                    of_repetition(burning, reps.first + r),
                )
            })
            .collect();
        for p in part {
            total.iter_mut().zip(p).for_each(|(t, v)| *t += v);
        }
    }
    let inv = 1.0 / reps.count as f64;
    total.iter_mut().for_each(|t| *t *= inv);
    total
}

/// The entries of `burning` of repetition `repetition`.
fn of_repetition(burning: &[(u64, usize, usize)], repetition: u64) -> &[(u64, usize, usize)] {
    let lo = burning.partition_point(|b| b.0 < repetition);
    let hi = burning.partition_point(|b| b.0 <= repetition);
    &burning[lo..hi]
}

/// W_J = i² R_c(F, n) h per arc step of one repetition, pressed and outside its arcs
/// `burning` (sorted step ranges), summed per sample interval, J.
fn joule(
    plan: &Plan<'_>,
    spark: &SparkModel,
    series: &ArcSeries<'_>,
    seed: u64,
    repetition: u64,
    burning: &[(u64, usize, usize)],
) -> Vec<f64> {
    let mut out = vec![0.0; series.force_n.len()];
    let mut cells = plan.cells(seed, repetition);
    let phase = plan.phase_rad(seed, repetition);
    let (pair, mu) = (&spark.pair, spark.constants.mu);
    let rho = pair.rho_sum_ohm_m();
    let h = plan.step_s();
    let mut arcs = burning.iter().peekable();
    for j in 0..plan.steps() {
        while arcs.next_if(|&&(_, _, j1)| j1 <= j).is_some() {}
        if arcs.peek().is_some_and(|&&(_, j0, _)| j0 <= j) {
            continue;
        }
        let tau = (j as f64 + 0.5) * h;
        let s = plan.sample(tau);
        if !(s.contact && s.force_n > 0.0) {
            continue;
        }
        let n = spark.spots.quantile(cells.uniform(plan.cell_at(tau))) as f64;
        let r = contact_resistance_ohm(s.force_n, n, pair.hardness_pa, mu, rho);
        let i = plan.current_at_a(s.current_rms_a, phase, tau);
        out[plan.interval(tau)] += i * i * r * h;
    }
    out
}

#[cfg(test)]
mod tests;
