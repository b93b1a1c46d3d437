//! The supply-voltage criterion, paper eq. 10.
//!
//! When the a-spots vaporise at t0 the strip keeps the potential it had (point A of Figure 7b)
//! while the wire follows the supply. During the detachment Δt the largest gap voltage is
//! ΔU_m(t0) = U_m · max_{Δt_x ∈ [0, Δt]} |sin(ω t0) − sin(ω (t0 + Δt_x))|.
//! A spark needs ΔU_m above the breakdown voltage (10–20 V for graphite on copper, paper ref. 27)
//! at every t0, so the criterion is the minimum of ΔU_m over one cycle.
//!
//! Choice: the paper sets U_m = 27.5 kV, the nominal (RMS) voltage of the line, and uses it as the
//! sine amplitude; its 21.3 V follows from that. The physical peak is √2 times higher, which makes
//! the criterion only easier to meet. We keep the paper's value as default and expose the amplitude.

use crate::check;
use crate::error::Result;
use crate::limits;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// The supply and the detachment that eq. 10 looks at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VoltageCriterion {
    /// Sine amplitude U_m, V (paper: 27.5e3).
    pub amplitude_v: f64,
    /// Angular frequency ω, rad/s (paper: 100π).
    pub omega_rad_s: f64,
    /// Detachment time Δt, s (paper: 3e-4).
    pub detachment_s: f64,
}

impl Default for VoltageCriterion {
    fn default() -> Self {
        VoltageCriterion {
            amplitude_v: 27.5e3,
            omega_rad_s: 100.0 * PI,
            detachment_s: 3e-4,
        }
    }
}

/// Detachment time from train speed and contact width, Δt = l0 / v (paper §2.2: 25 mm at
/// 300 km/h gives 3e-4 s).
pub fn detachment_time_s(contact_width_m: f64, speed_m_s: f64) -> Result<f64> {
    check::positive("contact_width_m", contact_width_m, "m")?;
    check::positive("speed_m_s", speed_m_s, "m/s")?;
    Ok(contact_width_m / speed_m_s)
}

impl VoltageCriterion {
    /// Check the parameters.
    pub fn validate(&self) -> Result<()> {
        check::positive("amplitude_v", self.amplitude_v, "V")?;
        // Supplies from 1 mHz to 1 MHz, detachments up to 1e6 s: ω·t stays far inside f64.
        check::within(
            "omega_rad_s (2π × frequency_hz)",
            self.omega_rad_s,
            TAU * 1e-3,
            TAU * 1e6,
            "rad/s",
        )?;
        check::within(
            "detachment_s",
            self.detachment_s,
            f64::MIN_POSITIVE,
            1e6,
            "s",
        )?;
        Ok(())
    }

    /// Period of the supply, s.
    pub fn period_s(&self) -> f64 {
        TAU / self.omega_rad_s
    }

    /// ΔU_m(t0), eq. 10, in V. The inner maximum is taken in closed form: on [ωt0, ω(t0+Δt)]
    /// the difference is extreme at the far end or where the sine has a crest (sin = ±1).
    pub fn max_gap_voltage_v(&self, t0_s: f64) -> f64 {
        let a = self.omega_rad_s * t0_s;
        let b = a + self.omega_rad_s * self.detachment_s;
        let sa = a.sin();
        let mut worst = (sa - b.sin()).abs();
        // Crests θ = π/2 + mπ inside (a, b]; two consecutive ones already cover ±1.
        let first = ((a - FRAC_PI_2) / PI).floor() + 1.0;
        for m in [first, first + 1.0] {
            let theta = FRAC_PI_2 + m * PI;
            if theta <= b {
                let crest = if (m as i64).rem_euclid(2) == 0 {
                    1.0
                } else {
                    -1.0
                };
                worst = worst.max((sa - crest).abs());
            }
        }
        self.amplitude_v * worst
    }

    /// ΔU_m over one cycle at `n_points` equally spaced t0 (for Figure 8), returning (t0, ΔU_m).
    /// `n_points` must lie in [2, [`limits::MAX_VOLTAGE_POINTS`]].
    pub fn cycle(&self, n_points: u64) -> Result<(Vec<f64>, Vec<f64>)> {
        let n = limits::count("n_points", n_points, 2, limits::MAX_VOLTAGE_POINTS)?;
        Ok(self.scan(n as usize))
    }

    fn scan(&self, n_points: usize) -> (Vec<f64>, Vec<f64>) {
        let period = self.period_s();
        let t: Vec<f64> = (0..n_points)
            .map(|i| period * i as f64 / n_points as f64)
            .collect();
        let u = t.iter().map(|&t0| self.max_gap_voltage_v(t0)).collect();
        (t, u)
    }

    /// The minimum of ΔU_m over a cycle and the t0 where it occurs, (t0 s, ΔU_m V).
    ///
    /// A scan of 4096 points brackets the minimum; golden-section search on the bracket then
    /// converges to the accuracy of f64 arithmetic (the function is unimodal on the bracket).
    pub fn minimum(&self) -> (f64, f64) {
        let n = 4096;
        let (t, u) = self.scan(n);
        let k = (0..n)
            .min_by(|&i, &j| u[i].total_cmp(&u[j]))
            .expect("n > 0");
        let h = self.period_s() / n as f64;
        let (mut lo, mut hi) = (t[k] - h, t[k] + h);
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
        let (mut f1, mut f2) = (self.max_gap_voltage_v(x1), self.max_gap_voltage_v(x2));
        for _ in 0..200 {
            if f1 <= f2 {
                hi = x2;
                (x2, f2) = (x1, f1);
                x1 = hi - g * (hi - lo);
                f1 = self.max_gap_voltage_v(x1);
            } else {
                lo = x1;
                (x1, f1) = (x2, f2);
                x2 = lo + g * (hi - lo);
                f2 = self.max_gap_voltage_v(x2);
            }
        }
        let t0 = 0.5 * (lo + hi);
        (t0.rem_euclid(self.period_s()), self.max_gap_voltage_v(t0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Independent reference: near a crest, with a = π/2 − x, the worst gap is the larger of
    /// 1 − cos x (crest inside the window) and cos x − cos(D − x) (far end), D = ωΔt. The
    /// minimum over t0 balances the two: 1 + cos(D − x) = 2 cos x, solved here by bisection.
    fn balanced_minimum_v(c: &VoltageCriterion) -> f64 {
        let d = c.omega_rad_s * c.detachment_s;
        let (mut lo, mut hi) = (0.0, d / 2.0);
        for _ in 0..200 {
            let x = 0.5 * (lo + hi);
            if 1.0 - x.cos() < x.cos() - (d - x).cos() {
                lo = x
            } else {
                hi = x
            }
        }
        c.amplitude_v * (1.0 - (0.5 * (lo + hi)).cos())
    }

    #[test]
    fn paper_minimum_is_about_21_volts() {
        let c = VoltageCriterion::default();
        let (t0, u) = c.minimum();
        let reference = balanced_minimum_v(&c);
        assert!(
            (u - reference).abs() < 1e-9 * reference,
            "{u} vs {reference}"
        );
        // Paper §2.2: "about 21.3 V" on a 2e-6 s × 3e-8 s grid; the exact value is 20.9 V.
        assert!((20.5..21.5).contains(&u), "{u}");
        // The minimum sits just before a crest of the sine (t0 = T/4 or 3T/4 minus ~0.12 ms).
        let quarter = c.period_s() / 4.0;
        let off = (t0 % (2.0 * quarter)) - quarter;
        assert!(off < 0.0 && off > -c.detachment_s, "t0 = {t0}");
    }

    /// The closed-form inner maximum equals a brute-force maximum over a fine Δt_x grid.
    #[test]
    fn inner_maximum_matches_brute_force() {
        let c = VoltageCriterion {
            detachment_s: 2.5e-3,
            ..Default::default()
        };
        for i in 0..400 {
            let t0 = c.period_s() * i as f64 / 400.0;
            let brute = (0..=20_000)
                .map(|j| {
                    let s = c.detachment_s * j as f64 / 20_000.0;
                    let w = c.omega_rad_s;
                    c.amplitude_v * ((w * t0).sin() - (w * (t0 + s)).sin()).abs()
                })
                .fold(0.0, f64::max);
            let exact = c.max_gap_voltage_v(t0);
            assert!(
                exact >= brute - 1e-6 && exact - brute < 0.02,
                "t0 {t0}: {exact} vs {brute}"
            );
        }
    }

    #[test]
    fn minimum_grows_with_detachment_time() {
        let u = |dt| {
            VoltageCriterion {
                detachment_s: dt,
                ..Default::default()
            }
            .minimum()
            .1
        };
        assert!(u(1e-4) < u(3e-4) && u(3e-4) < u(1e-3));
    }

    #[test]
    fn detachment_time_of_paper() {
        let dt = detachment_time_s(0.025, 300.0 / 3.6).unwrap();
        assert!((dt - 3e-4).abs() < 1e-15);
        assert!(detachment_time_s(0.025, 0.0).is_err());
    }
}
