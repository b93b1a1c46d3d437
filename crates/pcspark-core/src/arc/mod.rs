//! Arcs as events: ignition, burning and extinction of pantograph arcs, their voltage and energy,
//! and the percentage of arcing NQ (EN 50317 / EN 50367).
//!
//! The spark criterion of the paper (eq. 9: the a-spot reaches the wire's boiling point) and the
//! loss of contact ignite arcs; what an arc then does is modelled here, on a time step of its own
//! (force, gap and current resampled from the dynamics series), so that arc statistics do not
//! depend on the dynamics step:
//!
//! - **a-spot renewal.** The a-spot population is renewed each time the strip has slid one
//!   renewal length ℓ_r along the wire (default: the contact width l0 = 25 mm of the paper's
//!   §2.2, after which the wire surface under the strip is entirely new). Each renewal cell, fixed
//!   in space, draws one spot count n from the eq. 15 distribution; a cell boils while
//!   θm(F, I, n) ≥ θG (eq. 9), i.e. u_cell < P(n ≤ n_c(F, I)) as in the spark-rate kernel.
//! - **Ignition.** A *contact* arc ignites across the micro-gap of a boiling cell while the strip
//!   is pressed on the wire; a *separation* arc is drawn when the head leaves the wire under
//!   current. Both need a current of at least the minimum arc current.
//! - **Quenching.** Metallic contact re-established quenches the arc: the head touches the wire
//!   and the spots of the present cell carry the current without boiling.
//! - **AC current zero.** At each zero of the 50 Hz current the arc goes out unless the supply
//!   re-ignites it: the largest voltage the supply can build up across the gap within the
//!   re-ignition window (the paper's eq. 10 ΔU_m at t0 = the zero, window Δt = l0 / v) must reach
//!   the gap's breakdown voltage U_b + E_b·l.
//! - **Voltage and energy.** The arc voltage follows [`voltage`]; each event integrates
//!   E = ∫ u_arc |i| dt.
//!
//! Every repetition draws its renewal cells and the phase of the current from counter-based
//! streams, so results are bit-identical whatever the thread count.

pub mod burn;
pub mod voltage;

use crate::check;
use crate::error::{Error, Result};
use crate::limits;
use crate::spark::rate::{Repetitions, SparkModel, in_pool};
use rayon::prelude::*;
use std::f64::consts::FRAC_PI_2;
use voltage::{Characteristic, VoltageModel};

/// Parameters of the arc model (sources and ranges in docs/model.md, "Arcs").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArcParameters {
    /// Contact width l0 of strip on wire, m (paper §2.2: 25 mm): the default renewal length and,
    /// over the speed, the default re-ignition window (the paper's detachment time Δt).
    pub contact_width_m: f64,
    /// Sliding length over which the a-spot population renews, m (None: `contact_width_m`).
    pub renewal_length_m: Option<f64>,
    /// Time step of the arc model, s.
    pub step_s: f64,
    /// Supply frequency, Hz; 0 for a DC supply (no current zeros).
    pub frequency_hz: f64,
    /// Phase of the current at t = 0, rad (None: drawn uniformly per repetition).
    pub phase_rad: Option<f64>,
    /// Angle by which the supply voltage leads the current, rad, in [−π/2, π/2].
    pub power_factor_angle_rad: f64,
    /// Amplitude U_m of the supply voltage in eq. 10, V (paper: 27.5 kV).
    pub supply_amplitude_v: f64,
    /// Window after a current zero within which the supply can re-ignite the arc, s
    /// (None: `contact_width_m` / speed, the paper's Δt of eq. 10).
    pub reignition_window_s: Option<f64>,
    /// Breakdown voltage U_b of a vanishing gap, V (paper §2.2, its ref. 27: 10–20 V for graphite
    /// on copper).
    pub breakdown_v: f64,
    /// Breakdown field E_b of the hot gap after a current zero, V/m.
    pub breakdown_field_v_m: f64,
    /// Length of the micro-gap across which a contact arc burns, m.
    pub micro_gap_m: f64,
    /// Minimum arc current, A: below it no arc ignites (Holm: 0.43 A for copper).
    pub min_current_a: f64,
    /// Static arc characteristic (also the dynamic model's steady state).
    pub characteristic: Characteristic,
    /// Static or dynamic arc voltage.
    pub voltage_model: VoltageModel,
}

impl Default for ArcParameters {
    fn default() -> Self {
        ArcParameters {
            contact_width_m: 0.025,
            renewal_length_m: None,
            step_s: 2e-5,
            frequency_hz: 50.0,
            phase_rad: None,
            power_factor_angle_rad: 0.0,
            supply_amplitude_v: 27.5e3,
            reignition_window_s: None,
            breakdown_v: 20.0,
            breakdown_field_v_m: 3e6,
            micro_gap_m: 1e-5,
            min_current_a: 0.43,
            characteristic: Characteristic::ayrton_carbon(),
            voltage_model: VoltageModel::Static,
        }
    }
}

impl ArcParameters {
    /// Check every parameter.
    pub fn validate(&self) -> Result<()> {
        check::within("contact_width_m", self.contact_width_m, 1e-4, 1.0, "m")?;
        if let Some(l) = self.renewal_length_m {
            check::within("renewal_length_m", l, 1e-5, 100.0, "m")?;
        }
        check::within("arc_step_s", self.step_s, 1e-7, 1e-3, "s")?;
        check::within("frequency_hz", self.frequency_hz, 0.0, 1e3, "Hz")?;
        if let Some(p) = self.phase_rad {
            check::within("phase_rad", p, -1e3, 1e3, "rad")?;
        }
        let pf = self.power_factor_angle_rad;
        check::within("power_factor_angle_rad", pf, -FRAC_PI_2, FRAC_PI_2, "rad")?;
        check::positive("supply_amplitude_v", self.supply_amplitude_v, "V")?;
        if let Some(w) = self.reignition_window_s {
            check::within("reignition_window_s", w, 1e-9, 1.0, "s")?;
        }
        check::non_negative("breakdown_v", self.breakdown_v, "V")?;
        check::non_negative("breakdown_field_v_m", self.breakdown_field_v_m, "V/m")?;
        check::within("micro_gap_m", self.micro_gap_m, 0.0, 1e-2, "m")?;
        check::within("min_current_a", self.min_current_a, 1e-6, 1e4, "A")?;
        self.characteristic.validate()?;
        self.voltage_model.validate()
    }

    /// Renewal length ℓ_r, m.
    pub fn renewal_m(&self) -> f64 {
        self.renewal_length_m.unwrap_or(self.contact_width_m)
    }

    /// Re-ignition window at `speed_m_s`, s.
    pub fn window_s(&self, speed_m_s: f64) -> f64 {
        self.reignition_window_s
            .unwrap_or(self.contact_width_m / speed_m_s)
    }

    /// Breakdown voltage of a gap of `length_m`, V.
    #[inline]
    pub fn breakdown_at_v(&self, length_m: f64) -> f64 {
        self.breakdown_v + self.breakdown_field_v_m * length_m
    }
}

/// A dynamics series as the arc model sees it: samples at `start_s + k·dt_s`.
#[derive(Clone, Copy, Debug)]
pub struct ArcSeries<'a> {
    /// Time of the first sample, s.
    pub start_s: f64,
    /// Sampling step, s.
    pub dt_s: f64,
    /// Sliding speed of the strip along the wire, m/s.
    pub speed_m_s: f64,
    /// Contact force F(k), N.
    pub force_n: &'a [f64],
    /// Current magnitude I(k) (RMS envelope), A: eq. 9's I and the amplitude I·√2 of the 50 Hz
    /// current (I itself on DC).
    pub current_a: &'a [f64],
    /// Head-to-wire gap g(k), m: positive while the contact is lost, negative while the penalty
    /// contact is pressed (None: the contact is F > 0 and an open gap has zero length).
    pub gap_m: Option<&'a [f64]>,
    /// Along-track position of the contact point x(k), m (None: `speed_m_s`·(t − `start_s`)).
    pub position_m: Option<&'a [f64]>,
}

impl ArcSeries<'_> {
    /// Check lengths, finiteness and signs.
    pub fn validate(&self) -> Result<()> {
        let n = self.force_n.len();
        if n == 0 {
            return Err(Error::out_of_range(
                "force_n.len()",
                0.0,
                "[1, inf)",
                "samples",
            ));
        }
        check::within("start_s", self.start_s, -1e9, 1e9, "s")?;
        check::within("dt_s", self.dt_s, 1e-7, 1.0, "s")?;
        check::within("speed_m_s", self.speed_m_s, 1e-3, 1e3, "m/s")?;
        check::finite_series("force_n", self.force_n)?;
        check::same_length("force_n", n, "current_a", self.current_a.len())?;
        check::non_negative_series("current_a", self.current_a, "A")?;
        if let Some(g) = self.gap_m {
            check::same_length("force_n", n, "gap_m", g.len())?;
            check::finite_series("gap_m", g)?;
        }
        if let Some(x) = self.position_m {
            check::same_length("force_n", n, "position_m", x.len())?;
            check::finite_series("position_m", x)?;
        }
        Ok(())
    }

    /// Duration covered by the series, K·Δt, s.
    pub fn duration_s(&self) -> f64 {
        self.force_n.len() as f64 * self.dt_s
    }
}

/// How an arc burns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArcKind {
    /// Across the micro-gap of boiling spots, the strip pressed on the wire throughout.
    Contact,
    /// Across an opened gap: the contact was lost at some time while the arc burned.
    Separation,
}

impl ArcKind {
    /// `contact` or `separation`.
    pub fn name(&self) -> &'static str {
        match self {
            ArcKind::Contact => "contact",
            ArcKind::Separation => "separation",
        }
    }
}

/// One arc from ignition to extinction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArcEvent {
    /// Repetition index (stream number) of the Monte Carlo experiment.
    pub repetition: u64,
    /// Ignition time, s.
    pub start_s: f64,
    /// Along-track position at ignition, m.
    pub x_m: f64,
    /// Burning time, s (current zeros it survived included).
    pub duration_s: f64,
    /// E = ∫ u_arc |i| dt, J.
    pub energy_j: f64,
    /// Largest arc voltage, V.
    pub peak_voltage_v: f64,
    /// How it burned.
    pub kind: ArcKind,
    /// Current zeros at which the supply re-ignited it.
    pub reignitions: u32,
}

/// The arcs of every repetition of one run.
#[derive(Clone, Debug, PartialEq)]
pub struct ArcRun {
    /// Events in order of repetition, then of ignition.
    pub events: Vec<ArcEvent>,
    /// Repetitions run.
    pub repetitions: Repetitions,
    /// Duration of the series, s.
    pub duration_s: f64,
    /// Sliding distance, m.
    pub distance_m: f64,
}

/// Means over the repetitions of one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArcSummary {
    /// Arcs per repetition.
    pub arcs: f64,
    /// Arcs of at least `min_arc_s` per repetition.
    pub counted_arcs: f64,
    /// Percentage of arcing NQ = Σ durations of the counted arcs / duration × 100 (EN 50317).
    pub nq_pct: f64,
    /// Arcs per km of line.
    pub arcs_per_km: f64,
    /// Arc energy per km of line, J/km.
    pub energy_j_per_km: f64,
    /// Mean arc duration, s (over all arcs of all repetitions; 0 without arcs).
    pub mean_arc_s: f64,
    /// Longest arc, s.
    pub max_arc_s: f64,
    /// Largest arc voltage, V.
    pub peak_voltage_v: f64,
}

/// Arc steps of one repetition at most (duration / arc step).
pub const MAX_ARC_STEPS: f64 = 1e9;

impl ArcRun {
    /// Summary statistics, counting in NQ the arcs of at least `min_arc_s`.
    pub fn summary(&self, min_arc_s: f64) -> Result<ArcSummary> {
        check::non_negative("min_arc_s", min_arc_s, "s")?;
        let reps = self.repetitions.count as f64;
        let counted = self.events.iter().filter(|e| e.duration_s >= min_arc_s);
        let counted_time = counted.clone().fold(0.0, |t, e| t + e.duration_s);
        let arcs = self.events.len() as f64;
        let energy = self.events.iter().fold(0.0, |t, e| t + e.energy_j);
        let km = self.distance_m / 1e3;
        let total_s = self.events.iter().fold(0.0, |t, e| t + e.duration_s);
        let max = |f: fn(&ArcEvent) -> f64| self.events.iter().map(f).fold(0.0, f64::max);
        // Sums start at +0.0 (an empty f64 sum is −0.0), so a run without arcs reports 0.
        Ok(ArcSummary {
            arcs: arcs / reps,
            counted_arcs: counted.count() as f64 / reps,
            nq_pct: 100.0 * counted_time / (self.duration_s * reps),
            arcs_per_km: arcs / (reps * km),
            energy_j_per_km: energy / (reps * km),
            mean_arc_s: if arcs > 0.0 { total_s / arcs } else { 0.0 },
            max_arc_s: max(|e| e.duration_s),
            peak_voltage_v: max(|e| e.peak_voltage_v),
        })
    }
}

/// Run the arc model over `series` for `reps` repetitions on `n_threads` threads (None: rayon's
/// global pool); events are concatenated in repetition order, the same bits for any thread count.
pub fn run(
    params: &ArcParameters,
    spark: &SparkModel,
    series: &ArcSeries<'_>,
    reps: Repetitions,
    n_threads: Option<usize>,
) -> Result<ArcRun> {
    let plan = plan(params, spark, series, reps)?;
    let per_rep: Vec<Vec<ArcEvent>> = in_pool(n_threads, || {
        (0..reps.count)
            .into_par_iter()
            .map(|r| plan.repetition(reps.seed, reps.first + r))
            .collect()
    })?;
    Ok(ArcRun {
        events: per_rep.into_iter().flatten().collect(),
        repetitions: reps,
        duration_s: series.duration_s(),
        distance_m: series.speed_m_s * series.duration_s(),
    })
}

/// The validated plan of a run of `reps` over `series` on the arc model's time step (the arc
/// steps of one repetition checked against [`MAX_ARC_STEPS`]).
pub(crate) fn plan<'a>(
    params: &'a ArcParameters,
    spark: &'a SparkModel,
    series: &'a ArcSeries<'a>,
    reps: Repetitions,
) -> Result<burn::Plan<'a>> {
    params.validate()?;
    series.validate()?;
    limits::count("repetitions", reps.count, 1, limits::MAX_REPETITIONS)?;
    limits::count("first_repetition", reps.first, 0, u64::MAX - reps.count)?;
    let steps = (series.duration_s() / params.step_s).round().max(1.0);
    limits::size(
        "arc_step_s",
        params.step_s,
        "s",
        "arc steps",
        steps,
        MAX_ARC_STEPS,
    )?;
    Ok(burn::Plan::new(params, spark, series, steps as usize))
}

#[cfg(test)]
mod tests;
