//! One repetition of the arc model: the state machine of ignition, burning, current zeros and
//! quenching on the arc model's own time step (module doc of [`super`]).

use super::voltage::ArcState;
use super::{ArcEvent, ArcKind, ArcParameters, ArcSeries};
use crate::random::Stream;
use crate::spark::rate::SparkModel;
use crate::spark::temperature::critical_count_scale;
use crate::spark::voltage::VoltageCriterion;
use std::f64::consts::{PI, SQRT_2, TAU};

/// Domain keys that keep the arc model's streams apart from the spark-rate kernel's.
const CELL_DOMAIN: u64 = 0x6172_635f_6365_6c6c; // "arc_cell"
const PHASE_DOMAIN: u64 = 0x6172_635f_7068_6173; // "arc_phas"

/// Per interval between samples k and k+1 (the last sample held alone): pressed at both ends
/// and P(n ≤ n_c) = 0 at the ends' largest current and smallest force, an upper bound of n_c
/// over the interval.
fn quiet_intervals(spark: &SparkModel, scale: f64, ser: &ArcSeries<'_>) -> Vec<bool> {
    let n = ser.force_n.len();
    let pressed = |k: usize| match ser.gap_m {
        Some(g) => g[k] < 0.0 && ser.force_n[k] > 0.0,
        None => ser.force_n[k] > 0.0,
    };
    (0..n)
        .map(|k| {
            let k1 = (k + 1).min(n - 1);
            let (f, i) = (
                ser.force_n[k].min(ser.force_n[k1]),
                ser.current_a[k].max(ser.current_a[k1]),
            );
            pressed(k) && pressed(k1) && spark.spots.cdf(scale * i * i / f) == 0.0
        })
        .collect()
}

/// ⌊v⌋ as an integer, without a libm call.
#[inline]
fn floor_i64(v: f64) -> i64 {
    let t = v as i64;
    t - ((t as f64) > v) as i64
}

/// The renewal cells of one repetition: the uniform draw of the present cell, kept while the
/// strip is in it.
pub(crate) struct Cells {
    stream: Stream,
    cell: i64,
    u: f64,
}

impl Cells {
    fn new(stream: Stream) -> Self {
        Cells {
            stream,
            cell: i64::MIN,
            u: 0.0,
        }
    }

    /// The uniform of cell `cell` (one hash per cell, not per step).
    #[inline]
    pub(crate) fn uniform(&mut self, cell: i64) -> f64 {
        if cell != self.cell {
            self.cell = cell;
            self.u = self.stream.uniform_at(cell as u64);
        }
        self.u
    }
}

/// The phase of the 50 Hz current at the arc steps: sin ψ by rotation from step to step,
/// exact every [`Wave::RESYNC`] steps; a current zero is a change of sign of sin ψ.
struct Wave {
    omega: f64,
    phase: f64,
    start_s: f64,
    step_s: f64,
    /// sin and cos of ω·h.
    rotation: (f64, f64),
    sin: f64,
    cos: f64,
    /// The next step is evaluated exactly and reports no zero (after skipped steps).
    resume: bool,
}

impl Wave {
    /// Steps between exact evaluations (the rotation's rounding stays below 1e-13).
    const RESYNC: usize = 256;

    fn new(omega: f64, phase: f64, plan: &Plan<'_>) -> Self {
        let (s, c) = (omega * plan.step_s).sin_cos();
        Wave {
            omega,
            phase,
            start_s: plan.series.start_s,
            step_s: plan.step_s,
            rotation: (s, c),
            sin: 0.0,
            cos: 1.0,
            resume: true,
        }
    }

    /// Phase ψ at `tau_s`, rad.
    fn psi(&self, tau_s: f64) -> f64 {
        phase_at(self.omega, self.phase, self.start_s + tau_s)
    }

    /// Move to step `j`; true when the current crossed zero since step j − 1.
    #[inline]
    fn advance(&mut self, j: usize) -> bool {
        if self.omega == 0.0 {
            return false;
        }
        let before = self.sin;
        let resumed = std::mem::take(&mut self.resume);
        if resumed || j % Self::RESYNC == 0 {
            (self.sin, self.cos) = self.psi((j as f64 + 0.5) * self.step_s).sin_cos();
        } else {
            let (s, c) = self.rotation;
            (self.sin, self.cos) = (self.sin * c + self.cos * s, self.cos * c - self.sin * s);
        }
        !resumed && (before < 0.0) != (self.sin < 0.0)
    }
}

/// Phase ψ = ω·t + φ of the current at time `t_s`, rad.
#[inline]
fn phase_at(omega_rad_s: f64, phase_rad: f64, t_s: f64) -> f64 {
    omega_rad_s * t_s + phase_rad
}

/// The multiple of π nearest to the phase `psi`: the current zero just crossed.
fn nearest_zero(psi: f64) -> f64 {
    (psi / PI).round() * PI
}

/// Everything a repetition needs, computed once per run.
pub struct Plan<'a> {
    params: &'a ArcParameters,
    spark: &'a SparkModel,
    series: &'a ArcSeries<'a>,
    steps: usize,
    step_s: f64,
    scale: f64,
    criterion: Option<VoltageCriterion>,
    /// 1 / ℓ_r, 1/m.
    inv_renewal: f64,
    /// 1 / Δt of the series, 1/s.
    inv_dt: f64,
    /// Per dynamics interval [k, k+1]: nothing can ignite in it ([`Plan::quiet_until`]).
    quiet: Vec<bool>,
    start_x_m: f64,
}

/// The inputs resampled at one arc step.
pub(crate) struct Sample {
    /// The strip presses on the wire.
    pub(crate) contact: bool,
    /// Contact force, N.
    pub(crate) force_n: f64,
    /// Open gap (0 while pressed), m.
    pub(crate) gap_m: f64,
    /// Current magnitude (RMS envelope), A.
    pub(crate) current_rms_a: f64,
}

/// The arc burning now.
struct Burning {
    event: ArcEvent,
    state: ArcState,
}

impl<'a> Plan<'a> {
    /// The plan of a validated run of `steps` arc steps.
    pub fn new(
        params: &'a ArcParameters,
        spark: &'a SparkModel,
        series: &'a ArcSeries<'a>,
        steps: usize,
    ) -> Self {
        let criterion = (params.frequency_hz > 0.0).then(|| VoltageCriterion {
            amplitude_v: params.supply_amplitude_v,
            omega_rad_s: TAU * params.frequency_hz,
            detachment_s: params.window_s(series.speed_m_s),
        });
        let scale = critical_count_scale(&spark.pair, &spark.constants);
        Plan {
            quiet: quiet_intervals(spark, scale, series),
            params,
            spark,
            series,
            steps,
            step_s: series.duration_s() / steps as f64,
            scale,
            criterion,
            inv_renewal: 1.0 / params.renewal_m(),
            inv_dt: 1.0 / series.dt_s,
            start_x_m: series.position_m.map_or(0.0, |x| x[0]),
        }
    }

    /// Arc steps of the run.
    pub(crate) fn steps(&self) -> usize {
        self.steps
    }

    /// Length of one arc step, s (the series' duration over the steps).
    pub(crate) fn step_s(&self) -> f64 {
        self.step_s
    }

    /// The renewal cells of repetition `repetition` of the experiment seeded `seed`.
    pub(crate) fn cells(&self, seed: u64, repetition: u64) -> Cells {
        Cells::new(Stream::new(seed ^ CELL_DOMAIN, repetition))
    }

    /// Phase of the current at t = 0 in repetition `repetition`, rad.
    pub(crate) fn phase_rad(&self, seed: u64, repetition: u64) -> f64 {
        self.params
            .phase_rad
            .unwrap_or_else(|| TAU * Stream::new(seed ^ PHASE_DOMAIN, repetition).uniform_at(0))
    }

    /// The arcs of repetition `repetition` of the experiment seeded `seed`.
    pub fn repetition(&self, seed: u64, repetition: u64) -> Vec<ArcEvent> {
        let mut cells = self.cells(seed, repetition);
        let phase = self.phase_rad(seed, repetition);
        let mut wave = Wave::new(self.criterion.map_or(0.0, |c| c.omega_rad_s), phase, self);
        let mut events = Vec::new();
        let mut burning: Option<Burning> = None;
        let mut was_contact = true;
        // Current phase ψ_z of the zero from which an open gap's voltage recovers (no arc).
        let mut restrike: Option<f64> = None;
        let mut j = 0;
        while j < self.steps {
            let tau = (j as f64 + 0.5) * self.step_s;
            if burning.is_none() && restrike.is_none() && was_contact {
                if let Some(next) = self.quiet_until(tau) {
                    // At least one step on, whatever the rounding of the interval's end.
                    j = next.max(j + 1);
                    wave.resume = true;
                    continue;
                }
            }
            let s = self.sample(tau);
            let zero = wave.advance(j);
            let i = self.current_a(s.current_rms_a, wave.sin);
            let conducting = i.abs() >= self.params.min_current_a;
            let length = self.arc_length(&s);
            let boils = s.contact && self.boils(&mut cells, &s, tau);
            if let Some(b) = burning.as_mut() {
                let quenched = s.contact && !boils;
                let extinct = zero && !self.reignites(length, wave.psi(tau));
                if quenched || extinct {
                    events.push(burning.take().expect("burning").event);
                    restrike = (extinct && !s.contact).then(|| nearest_zero(wave.psi(tau)));
                } else {
                    b.event.reignitions += zero as u32;
                    self.burn(b, length, i, conducting);
                }
            } else if s.contact {
                restrike = None;
                if boils && conducting {
                    burning = Some(self.ignite(repetition, j, tau, length, i, ArcKind::Contact));
                }
            } else if was_contact && conducting {
                // The head leaves the wire under current: the arc is drawn.
                burning = Some(self.ignite(repetition, j, tau, length, i, ArcKind::Separation));
            } else if was_contact {
                restrike = Some(nearest_zero(wave.psi(tau)));
            } else if let Some(psi_z) = restrike {
                if conducting && self.restrikes(psi_z, wave.psi(tau), length) {
                    restrike = None;
                    burning = Some(self.ignite(repetition, j, tau, length, i, ArcKind::Separation));
                }
            }
            if let Some(b) = burning.as_mut() {
                if !s.contact {
                    b.event.kind = ArcKind::Separation;
                }
            }
            was_contact = s.contact;
            j += 1;
        }
        events.extend(burning.map(|b| b.event));
        events
    }

    /// When no arc burns and the head presses on the wire, the first arc step after the
    /// dynamics interval of `tau_s` if nothing can happen in it: pressed at both of its samples
    /// (so throughout) and no spot able to boil, P(n ≤ n_c) = 0 even for the largest current and
    /// the smallest force of its ends.
    fn quiet_until(&self, tau_s: f64) -> Option<usize> {
        let k = (tau_s * self.inv_dt) as usize;
        if !self.quiet.get(k).copied().unwrap_or(false) {
            return None;
        }
        let end = (k + 1) as f64 * self.series.dt_s;
        Some(((end / self.step_s - 0.5).ceil().max(0.0) as usize).min(self.steps))
    }

    /// The sample k whose interval [k, k+1) holds `tau_s` after the first sample (the last
    /// sample holds the rest).
    #[inline]
    pub(crate) fn interval(&self, tau_s: f64) -> usize {
        ((tau_s * self.inv_dt) as usize).min(self.series.force_n.len() - 1)
    }

    /// Force, gap and current at `tau_s` after the first sample (linear between samples, the
    /// last sample held).
    pub(crate) fn sample(&self, tau_s: f64) -> Sample {
        let ser = self.series;
        let q = tau_s * self.inv_dt;
        let k = self.interval(tau_s);
        let w = if k + 1 < ser.force_n.len() {
            q - k as f64
        } else {
            0.0
        };
        let at = |v: &[f64]| v[k] + w * (v.get(k + 1).copied().unwrap_or(v[k]) - v[k]);
        let force_n = at(ser.force_n);
        let gap_m = ser.gap_m.map_or(0.0, at);
        let contact = match ser.gap_m {
            Some(_) => gap_m < 0.0,
            None => force_n > 0.0,
        };
        Sample {
            contact,
            force_n,
            gap_m: gap_m.max(0.0),
            current_rms_a: at(ser.current_a),
        }
    }

    /// Along-track position at `tau_s`, m: the position series interpolated, or the sliding
    /// distance.
    fn position_m(&self, tau_s: f64) -> f64 {
        let ser = self.series;
        let Some(x) = ser.position_m else {
            return ser.speed_m_s * tau_s;
        };
        let q = tau_s * self.inv_dt;
        let k = (q as usize).min(x.len() - 1);
        match x.get(k + 1) {
            Some(&next) => x[k] + (q - k as f64) * (next - x[k]),
            None => x[k],
        }
    }

    /// The instantaneous current at `tau_s` of a repetition whose current has phase `phase_rad`
    /// at t = 0, A (its RMS envelope `rms_a`).
    pub(crate) fn current_at_a(&self, rms_a: f64, phase_rad: f64, tau_s: f64) -> f64 {
        let omega = self.criterion.map_or(0.0, |c| c.omega_rad_s);
        let psi = phase_at(omega, phase_rad, self.series.start_s + tau_s);
        self.current_a(rms_a, psi.sin())
    }

    /// The renewal cell under the strip at `tau_s`: cell c covers [c·ℓ_r, (c+1)·ℓ_r) of the
    /// first sample's position plus the sliding distance v·τ.
    #[inline]
    pub(crate) fn cell_at(&self, tau_s: f64) -> i64 {
        floor_i64((self.start_x_m + self.series.speed_m_s * tau_s) * self.inv_renewal)
    }

    /// The instantaneous current, A: I·√2·sin ψ on AC, I on DC.
    fn current_a(&self, rms_a: f64, sin_psi: f64) -> f64 {
        if self.criterion.is_some() {
            SQRT_2 * rms_a * sin_psi
        } else {
            rms_a
        }
    }

    /// The spots of the present renewal cell boil (eq. 9, θm ≥ θG): u_cell < P(n ≤ n_c).
    /// Cells are fixed in space: cell c covers [c·ℓ_r, (c+1)·ℓ_r) of the first sample's
    /// position plus the sliding distance v·τ (the strip slides on also where a cycled series
    /// repeats its positions).
    fn boils(&self, cells: &mut Cells, s: &Sample, tau_s: f64) -> bool {
        if s.force_n <= 0.0 {
            return true;
        }
        let p = self
            .spark
            .spots
            .cdf(self.scale * s.current_rms_a * s.current_rms_a / s.force_n);
        cells.uniform(self.cell_at(tau_s)) < p
    }

    /// Arc length: the open gap, at least the micro-gap.
    fn arc_length(&self, s: &Sample) -> f64 {
        s.gap_m.max(self.params.micro_gap_m)
    }

    /// At the current zero nearest to phase `psi`, the supply builds up ΔU_m (eq. 10 over the
    /// re-ignition window) across a gap of `length_m`: does it reach the breakdown voltage?
    fn reignites(&self, length_m: f64, psi: f64) -> bool {
        let Some(c) = self.criterion else {
            return true;
        };
        let supply_phase = nearest_zero(psi).rem_euclid(TAU) + self.params.power_factor_angle_rad;
        c.max_gap_voltage_v(supply_phase / c.omega_rad_s) >= self.params.breakdown_at_v(length_m)
    }

    /// After the arc went out at the current zero of phase `psi_z`, the strip holds the
    /// potential it had there while the wire follows the supply (eq. 10's construction):
    /// ΔU = U_m |sin(ψ_z + φ) − sin(ψ + φ)| at phase ψ. Does it break down the open gap?
    fn restrikes(&self, psi_z: f64, psi: f64, length_m: f64) -> bool {
        let pf = self.params.power_factor_angle_rad;
        let du = self.params.supply_amplitude_v * ((psi_z + pf).sin() - (psi + pf).sin()).abs();
        du >= self.params.breakdown_at_v(length_m)
    }

    fn ignite(
        &self,
        repetition: u64,
        j: usize,
        tau_s: f64,
        length_m: f64,
        current_a: f64,
        kind: ArcKind,
    ) -> Burning {
        let p = self.params;
        let mut b = Burning {
            event: ArcEvent {
                repetition,
                start_s: self.series.start_s + j as f64 * self.step_s,
                x_m: self.position_m(tau_s),
                duration_s: 0.0,
                energy_j: 0.0,
                peak_voltage_v: 0.0,
                kind,
                reignitions: 0,
            },
            state: ArcState::steady(&p.characteristic, length_m, current_a),
        };
        self.burn(&mut b, length_m, current_a, true);
        b
    }

    /// One step of burning: duration, and while the current flows, voltage and energy.
    fn burn(&self, b: &mut Burning, length_m: f64, current_a: f64, conducting: bool) {
        let p = self.params;
        let h = self.step_s;
        b.event.duration_s += h;
        if !conducting {
            return;
        }
        let (c, m) = (&p.characteristic, &p.voltage_model);
        b.state.advance(c, m, length_m, current_a, h);
        let u = b.state.voltage_v(c, m, length_m, current_a);
        b.event.energy_j += u * current_a.abs() * h;
        b.event.peak_voltage_v = b.event.peak_voltage_v.max(u);
    }
}
