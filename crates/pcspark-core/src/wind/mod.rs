//! Turbulent cross-wind on the catenary and the buffeting forces it exerts on the wires (paper
//! §4.1, Table 4: wind speed v_w and attack angle θ_A; modelling as in Song et al., VSD 2016,
//! reference notes §3.3).
//!
//! - Mean wind U at the wire height, blowing across the track, inclined by the attack angle θ_A
//!   above the horizontal.
//! - Fluctuations: along-wind u with the Kaimal spectrum, vertical w with the Panofsky spectrum,
//!   n S_u/u*² = 200 f/(1 + 50 f)^{5/3}, n S_w/u*² = 6 f/(1 + 4 f)², f = n z/U,
//!   u* = κ U / ln(z/z0) (κ = 0.4); Davenport spatial coherence exp(−C n Δx / U) along the track.
//! - Generation: spectral representation (Shinozuka & Deodatis 1996): at each frequency the
//!   cross-spectral matrix of the M points is Cholesky-factored, S = H Hᵀ, and
//!   u_j(t) = Σ_m Σ_l |H_jm(ω_l)| √(2Δω) cos(ω_l t + φ_ml) with independent uniform phases φ_ml
//!   drawn from the counter-based generator (deterministic for a seed).
//! - Quasi-steady buffeting force per unit length: drag ½ρ_a U_r² D C_D along the relative wind
//!   and lift ½ρ_a U_r² D C_L across it; U_r = √((U + u)² + w²) in the plane of the wind.
//!
//! Choice: the wires are treated as circular cylinders (C_D = 1.2 at Re ≈ 10⁴, C_L = 0) unless
//! the caller gives coefficients: the CFD coefficients of the grooved contact wire used by
//! Song et al. are not available to us.

pub mod grid;

use crate::check;
use crate::error::{Error, Num, Result};
use crate::limits;
use crate::random::Stream;
use std::f64::consts::{PI, TAU};

/// von Kármán constant.
const KARMAN: f64 = 0.4;

/// The wind climate at the wire height.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindConditions {
    /// Mean wind speed U at the wire height, m/s.
    pub mean_speed_m_s: f64,
    /// Attack angle θ_A of the mean wind above the horizontal, rad.
    pub attack_angle_rad: f64,
    /// Height of the wires above ground, m.
    pub height_m: f64,
    /// Aerodynamic roughness length z0, m (0.05 m: open country with low vegetation).
    pub roughness_m: f64,
    /// Davenport coherence decay constant C along the track, - (S15 default 16).
    pub coherence_decay: f64,
}

impl WindConditions {
    /// Check every value.
    pub fn validate(&self) -> Result<()> {
        check::positive("mean_speed_m_s", self.mean_speed_m_s, "m/s")?;
        check::within(
            "attack_angle_rad",
            self.attack_angle_rad,
            -PI / 2.0,
            PI / 2.0,
            "rad",
        )?;
        check::positive("roughness_m", self.roughness_m, "m")?;
        if !(self.height_m.is_finite() && self.height_m > self.roughness_m) {
            return Err(Error::out_of_range(
                "height_m",
                self.height_m,
                format!("({}, inf)", self.roughness_m),
                "m",
            ));
        }
        check::positive("coherence_decay", self.coherence_decay, "-")?;
        Ok(())
    }

    /// Friction velocity u* = κ U / ln(z/z0), m/s.
    pub fn friction_velocity_m_s(&self) -> f64 {
        KARMAN * self.mean_speed_m_s / (self.height_m / self.roughness_m).ln()
    }

    /// Kaimal along-wind one-sided spectrum S_u(n), m²/s² per Hz.
    pub fn along_wind_psd(&self, frequency_hz: f64) -> f64 {
        let us2 = self.friction_velocity_m_s().powi(2);
        let f = frequency_hz * self.height_m / self.mean_speed_m_s;
        200.0 * f * us2 / (frequency_hz * (1.0 + 50.0 * f).powf(5.0 / 3.0))
    }

    /// Panofsky vertical one-sided spectrum S_w(n), m²/s² per Hz.
    pub fn vertical_psd(&self, frequency_hz: f64) -> f64 {
        let us2 = self.friction_velocity_m_s().powi(2);
        let f = frequency_hz * self.height_m / self.mean_speed_m_s;
        6.0 * f * us2 / (frequency_hz * (1.0 + 4.0 * f).powi(2))
    }

    /// Davenport coherence of two points `distance_m` apart at `frequency_hz`.
    pub fn coherence(&self, frequency_hz: f64, distance_m: f64) -> f64 {
        (-self.coherence_decay * frequency_hz * distance_m.abs() / self.mean_speed_m_s).exp()
    }
}

/// How the turbulent field is sampled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindSampling {
    /// Number of frequency lines N.
    pub frequencies: usize,
    /// Cut-off frequency, Hz (the spectra above it are dropped).
    pub cutoff_hz: f64,
    /// Time step of the tabulated series, s.
    pub dt_s: f64,
    /// Number of time steps tabulated.
    pub steps: usize,
    /// Seed of the random phases.
    pub seed: u64,
}

/// Fluctuating wind u (along the mean wind) and w (normal to it) at points along the track,
/// tabulated on a time grid.
#[derive(Clone, Debug, PartialEq)]
pub struct WindField {
    /// Along-track positions of the points, m.
    pub positions_m: Vec<f64>,
    /// Time step, s.
    pub dt_s: f64,
    /// u[j][s] at point j and time s·dt, m/s.
    pub u_m_s: Vec<Vec<f64>>,
    /// w[j][s], m/s.
    pub w_m_s: Vec<Vec<f64>>,
}

impl WindField {
    /// Generate the field at `positions_m` for `conditions`.
    ///
    /// Deodatis' double-indexed frequencies ω_kl = (l + (k + 1)/M) Δω give the contribution of
    /// each independent phase set k its own frequencies, which makes one realisation carry the
    /// target variance and cross-correlation (ergodicity); the Cholesky factor is evaluated at
    /// the line centre ω_l. Cost O(M³N) for the factors and O(M²N·steps) for the series.
    pub fn generate(
        conditions: &WindConditions,
        positions_m: &[f64],
        sampling: &WindSampling,
    ) -> Result<Self> {
        conditions.validate()?;
        validate_sampling(sampling, positions_m)?;
        let (n, m) = (sampling.frequencies, positions_m.len());
        let d_omega = TAU * sampling.cutoff_hz / n as f64;
        let mut field = WindField {
            positions_m: positions_m.to_vec(),
            dt_s: sampling.dt_s,
            u_m_s: vec![vec![0.0; sampling.steps]; m],
            w_m_s: vec![vec![0.0; sampling.steps]; m],
        };
        for l in 0..n {
            let h = coherence_cholesky(conditions, positions_m, (l as f64 + 0.5) * d_omega / TAU);
            for c in 0..2 {
                let stream = Stream::new(sampling.seed, c as u64);
                for k in 0..m {
                    let omega = (l as f64 + (k as f64 + 1.0) / m as f64) * d_omega;
                    let f = omega / TAU;
                    // One-sided S(n) per Hz → per rad/s: S(ω) = S(n)/(2π).
                    let s = if c == 0 {
                        conditions.along_wind_psd(f)
                    } else {
                        conditions.vertical_psd(f)
                    } / TAU;
                    let scale = (2.0 * s * d_omega).sqrt();
                    let phase = TAU * stream.uniform_at((l * m + k) as u64);
                    let out = if c == 0 {
                        &mut field.u_m_s
                    } else {
                        &mut field.w_m_s
                    };
                    for (j, series) in out.iter_mut().enumerate().skip(k) {
                        add_cosine(series, scale * h[j * m + k], omega * sampling.dt_s, phase);
                    }
                }
            }
        }
        Ok(field)
    }

    /// (u, w) at point `j` and time `t_s` (linear interpolation in time; clamped to the record).
    pub fn velocity_m_s(&self, j: usize, t_s: f64) -> (f64, f64) {
        let last = self.u_m_s[j].len() - 1;
        let x = (t_s / self.dt_s).clamp(0.0, last as f64);
        let i = (x as usize).min(last.saturating_sub(1));
        let a = x - i as f64;
        let lerp = |v: &[f64]| {
            if last == 0 {
                v[0]
            } else {
                v[i] + a * (v[i + 1] - v[i])
            }
        };
        (lerp(&self.u_m_s[j]), lerp(&self.w_m_s[j]))
    }
}

/// Add amplitude·cos(ω·s·dt + phase) for s = 0, 1, ... by complex rotation (no trig per sample).
fn add_cosine(series: &mut [f64], amplitude: f64, omega_dt: f64, phase: f64) {
    let (mut re, mut im) = (amplitude * phase.cos(), amplitude * phase.sin());
    let (c, s) = (omega_dt.cos(), omega_dt.sin());
    for v in series.iter_mut() {
        *v += re;
        (re, im) = (re * c - im * s, re * s + im * c);
    }
}

/// Lowest spectral cut-off, Hz (as the line field's): below it the lines' spacing underflows.
pub const MIN_CUTOFF_HZ: f64 = 1e-6;

fn validate_sampling(sampling: &WindSampling, positions_m: &[f64]) -> Result<()> {
    if !(sampling.cutoff_hz.is_finite() && sampling.cutoff_hz >= MIN_CUTOFF_HZ) {
        return Err(Error::out_of_range(
            "cutoff_hz",
            sampling.cutoff_hz,
            format!("[{MIN_CUTOFF_HZ}, inf)"),
            "Hz",
        ));
    }
    check::positive("dt_s", sampling.dt_s, "s")?;
    if sampling.frequencies < 2 {
        return Err(Error::out_of_range(
            "frequencies",
            sampling.frequencies as f64,
            "[2, inf)",
            "-",
        ));
    }
    if sampling.steps < 1 {
        return Err(Error::out_of_range("steps", 0.0, "[1, inf)", "-"));
    }
    if sampling.cutoff_hz * sampling.dt_s > 0.5 {
        return Err(Error::out_of_range(
            "dt_s",
            sampling.dt_s,
            format!(
                "(0, 0.5 / cutoff_hz] = (0, {}] (Nyquist of cutoff_hz = {} Hz)",
                Num(0.5 / sampling.cutoff_hz),
                Num(sampling.cutoff_hz)
            ),
            "s",
        ));
    }
    if positions_m.is_empty() {
        return Err(Error::out_of_range(
            "positions_m.len()",
            0.0,
            "[1, inf)",
            "-",
        ));
    }
    check::finite_series("positions_m", positions_m)?;
    validate_size(sampling, positions_m.len())
}

/// Frequencies, positions and positions × steps within the limits of [`crate::limits`].
fn validate_size(sampling: &WindSampling, positions: usize) -> Result<()> {
    let f = sampling.frequencies as u64;
    limits::count("frequencies", f, 2, limits::MAX_WIND_FREQUENCIES)?;
    limits::count(
        "len(positions_m)",
        positions as u64,
        1,
        limits::MAX_WIND_POSITIONS,
    )?;
    let samples = positions as f64 * sampling.steps as f64;
    let steps = sampling.steps as f64;
    limits::size(
        "steps",
        steps,
        "-",
        "positions x steps",
        samples,
        limits::MAX_WIND_SAMPLES,
    )
}

/// Lower Cholesky factor (row-major M×M) of the coherence matrix at one frequency.
fn coherence_cholesky(c: &WindConditions, x: &[f64], f: f64) -> Vec<f64> {
    let m = x.len();
    let mut l = vec![0.0; m * m];
    for i in 0..m {
        for j in 0..=i {
            let mut sum = c.coherence(f, x[i] - x[j]);
            for k in 0..j {
                sum -= l[i * m + k] * l[j * m + k];
            }
            if i == j {
                // Coincident points make the matrix singular: clamp round-off to zero.
                l[i * m + i] = sum.max(0.0).sqrt();
            } else if l[j * m + j] > 0.0 {
                l[i * m + j] = sum / l[j * m + j];
            }
        }
    }
    l
}

/// Aerodynamic data of one wire.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WireAerodynamics {
    /// Reference diameter D, m.
    pub diameter_m: f64,
    /// Drag coefficient C_D.
    pub drag_coefficient: f64,
    /// Lift coefficient C_L (positive to the left of the relative wind, seen from downstream).
    pub lift_coefficient: f64,
}

/// Air density at 15 °C, sea level, kg/m³.
pub const AIR_DENSITY_KG_M3: f64 = 1.225;

/// Quasi-steady buffeting force per unit length on a wire, (lateral, vertical) in N/m, for the
/// mean wind of `conditions` plus fluctuations u (along the mean wind) and w (normal to it, in
/// the vertical plane across the track). Lateral is the horizontal direction the wind blows to.
pub fn buffeting_force_n_m(
    conditions: &WindConditions,
    wire: &WireAerodynamics,
    u_m_s: f64,
    w_m_s: f64,
) -> (f64, f64) {
    let along = conditions.mean_speed_m_s + u_m_s;
    let ur2 = along * along + w_m_s * w_m_s;
    let q = 0.5 * AIR_DENSITY_KG_M3 * ur2 * wire.diameter_m;
    // Direction of the relative wind in the (lateral, vertical) plane.
    let angle = conditions.attack_angle_rad + w_m_s.atan2(along);
    let (s, c) = angle.sin_cos();
    let (drag, lift) = (q * wire.drag_coefficient, q * wire.lift_coefficient);
    (drag * c - lift * s, drag * s + lift * c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn conditions() -> WindConditions {
        WindConditions {
            mean_speed_m_s: 20.0,
            attack_angle_rad: 20f64.to_radians(),
            height_m: 6.0,
            roughness_m: 0.05,
            coherence_decay: 16.0,
        }
    }

    /// ∫ S_u dn = 6 u*² (Kaimal) and ∫ S_w dn = 1.5 u*² (Panofsky), closed forms of the spectra.
    #[test]
    fn spectra_integrate_to_their_closed_form_variances() {
        let c = conditions();
        let us2 = c.friction_velocity_m_s().powi(2);
        // Log-spaced midpoint rule from 1e-6 Hz to 1e4 Hz.
        let (mut su, mut sw) = (0.0, 0.0);
        let steps = 200_000;
        let (a, b) = (1e-6f64.ln(), 1e4f64.ln());
        for i in 0..steps {
            let x = a + (b - a) * (i as f64 + 0.5) / steps as f64;
            let n = x.exp();
            let dn = n * (b - a) / steps as f64;
            su += c.along_wind_psd(n) * dn;
            sw += c.vertical_psd(n) * dn;
        }
        assert!((su / us2 - 6.0).abs() < 0.01, "{}", su / us2);
        assert!((sw / us2 - 1.5).abs() < 0.005, "{}", sw / us2);
    }

    fn sampling(seed: u64) -> WindSampling {
        // 1024 lines to 5 Hz (Δf = 4.9 mHz); the record spans one full period of the
        // double-indexed frequencies, M/Δf = 819.2 s for M = 4 points.
        WindSampling {
            frequencies: 1024,
            cutoff_hz: 5.0,
            dt_s: 0.05,
            steps: 16384,
            seed,
        }
    }

    /// Independent target: ∫_0^{5 Hz} S_u(n) coh(n, Δx) dn by a fine midpoint rule.
    fn target_covariance(c: &WindConditions, dx: f64) -> f64 {
        let steps = 200_000;
        let df = 5.0 / steps as f64;
        (0..steps)
            .map(|l| (l as f64 + 0.5) * df)
            .map(|f| c.along_wind_psd(f) * c.coherence(f, dx) * df)
            .sum()
    }

    fn covariance(a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>() / a.len() as f64
    }

    /// One realisation, over its period, carries the variance and cross-covariance of the
    /// target spectrum and coherence (to the 2 % of the frequency discretisation).
    #[test]
    fn one_realisation_has_target_variance_and_covariance() {
        let c = conditions();
        let x = [0.0, 0.5, 5.0, 500.0];
        let f = WindField::generate(&c, &x, &sampling(4)).unwrap();
        for (j, dx) in [(0, 0.0), (1, 0.5), (2, 5.0), (3, 500.0)] {
            let got = covariance(&f.u_m_s[0], &f.u_m_s[j]);
            let want = target_covariance(&c, dx);
            let scale = target_covariance(&c, 0.0);
            assert!(
                (got - want).abs() < 0.02 * scale,
                "Δx = {dx}: {got} vs {want}"
            );
        }
        let var_w = covariance(&f.w_m_s[0], &f.w_m_s[0]);
        let us2 = c.friction_velocity_m_s().powi(2);
        // Panofsky to 5 Hz holds most of 1.5 u*².
        assert!(var_w > 0.8 * us2 && var_w < 1.5 * us2, "{var_w}");
        let mean = f.u_m_s[2].iter().sum::<f64>() / 16384.0;
        assert!(
            mean.abs() < 0.02 * target_covariance(&c, 0.0).sqrt(),
            "{mean}"
        );
    }

    #[test]
    fn deterministic_for_a_seed() {
        let c = conditions();
        let a = WindField::generate(&c, &[0.0, 10.0], &sampling(1)).unwrap();
        let b = WindField::generate(&c, &[0.0, 10.0], &sampling(1)).unwrap();
        let other = WindField::generate(&c, &[0.0, 10.0], &sampling(2)).unwrap();
        assert_eq!(a, b);
        assert_ne!(a, other);
        let (u, _) = a.velocity_m_s(1, 0.025);
        assert!((u - 0.5 * (a.u_m_s[1][0] + a.u_m_s[1][1])).abs() < 1e-12);
    }

    /// Without turbulence the force is the steady drag ½ρU²D C_D along the mean wind.
    #[test]
    fn steady_force_is_the_drag_along_the_wind() {
        let c = conditions();
        let wire = WireAerodynamics {
            diameter_m: 0.0139,
            drag_coefficient: 1.2,
            lift_coefficient: 0.0,
        };
        let (fy, fz) = buffeting_force_n_m(&c, &wire, 0.0, 0.0);
        let drag = 0.5 * 1.225 * 400.0 * 0.0139 * 1.2;
        assert!((fy.hypot(fz) - drag).abs() < 1e-12);
        assert!((fz.atan2(fy) - c.attack_angle_rad).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_conditions() {
        let bad = WindConditions {
            height_m: 0.01,
            ..conditions()
        };
        assert!(bad.validate().is_err());
        let coarse = WindSampling {
            frequencies: 1,
            ..sampling(0)
        };
        assert!(WindField::generate(&conditions(), &[0.0], &coarse).is_err());
        let aliased = WindSampling {
            dt_s: 0.2,
            ..sampling(0)
        };
        assert!(WindField::generate(&conditions(), &[0.0], &aliased).is_err());
    }
}
