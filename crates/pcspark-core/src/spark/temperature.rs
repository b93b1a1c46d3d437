//! Spot temperature by the Wiedemann–Franz closed form (paper eq. 6 and 9) and the spark
//! thresholds derived from it.
//!
//! With Wiedemann–Franz (λρ = Lθ) the Kohlrausch relation (eq. 3) integrates to
//! θm² − θ0² = V²/(4L); with the a-spot voltage of eq. 4 and the radius of eq. 7–8 this gives
//! eq. 9: θm = √(π μ H I² (ρ1+ρ2)² / (64 n L F) + θ0²).

use super::{ContactPair, SparkConstants};
use crate::check;
use crate::error::{Error, Result};
use std::f64::consts::PI;

/// θm² − θ0² per unit I²/(n F), i.e. π μ H (ρ1+ρ2)² / (64 L), in K²·N/A².
pub fn heating_coefficient(pair: &ContactPair, constants: &SparkConstants) -> f64 {
    PI * constants.mu * pair.hardness_pa * pair.rho_sum_ohm_m().powi(2) / (64.0 * constants.lorenz)
}

/// Spot temperature θm, eq. 9, in K. `force_n` must be positive (contact).
pub fn spot_temperature_k(
    current_a: f64,
    force_n: f64,
    n_spots: f64,
    pair: &ContactPair,
    constants: &SparkConstants,
) -> f64 {
    let rise = heating_coefficient(pair, constants) * current_a * current_a / (n_spots * force_n);
    (rise + constants.theta0_k * constants.theta0_k).sqrt()
}

/// Spot temperature θm from the current density J, eq. 6, in K.
pub fn spot_temperature_from_density_k(
    current_density_a_m2: f64,
    current_a: f64,
    n_spots: f64,
    rho_sum_ohm_m: f64,
    constants: &SparkConstants,
) -> f64 {
    let rise = current_density_a_m2 * rho_sum_ohm_m.powi(2) * PI * current_a
        / (64.0 * constants.lorenz * n_spots);
    (rise + constants.theta0_k * constants.theta0_k).sqrt()
}

/// Spot temperature from the contact voltage V by Wiedemann–Franz: θm² = θ0² + V²/(4L).
pub fn spot_temperature_from_voltage_k(voltage_v: f64, constants: &SparkConstants) -> f64 {
    (constants.theta0_k.powi(2) + voltage_v * voltage_v / (4.0 * constants.lorenz)).sqrt()
}

/// The largest a-spot count at which the spot still boils: θm ≥ θG ⇔ n ≤ n_c, with
/// n_c = π μ H I² (ρ1+ρ2)² / (64 L F (θG² − θ0²)). `force_n` must be positive.
pub fn critical_spot_count(
    current_a: f64,
    force_n: f64,
    pair: &ContactPair,
    constants: &SparkConstants,
) -> f64 {
    critical_count_scale(pair, constants) * current_a * current_a / force_n
}

/// n_c per unit I²/F: π μ H (ρ1+ρ2)² / (64 L (θG² − θ0²)), in N/A².
pub fn critical_count_scale(pair: &ContactPair, constants: &SparkConstants) -> f64 {
    let budget = pair.boiling_k.powi(2) - constants.theta0_k.powi(2);
    heating_coefficient(pair, constants) / budget
}

/// The current at which the spot reaches θG for given force and spot count, in A:
/// I_c = √((θG² − θ0²) · 64 n L F / (π μ H (ρ1+ρ2)²)).
pub fn threshold_current_a(
    force_n: f64,
    n_spots: f64,
    pair: &ContactPair,
    constants: &SparkConstants,
) -> f64 {
    let budget = pair.boiling_k.powi(2) - constants.theta0_k.powi(2);
    (budget * n_spots * force_n / heating_coefficient(pair, constants)).sqrt()
}

/// Element-wise inputs of eq. 9: equal-length series, one value per evaluation point.
#[derive(Clone, Copy, Debug)]
pub struct SpotSeries<'a> {
    /// Current I, A (≥ 0).
    pub current_a: &'a [f64],
    /// Contact force F, N (> 0).
    pub force_n: &'a [f64],
    /// a-spot count n (≥ 1; need not be an integer here).
    pub n_spots: &'a [f64],
    /// Hardness H, Pa (> 0).
    pub hardness_pa: &'a [f64],
    /// Strip resistivity ρ1, Ω·m (> 0).
    pub rho_strip_ohm_m: &'a [f64],
    /// Wire resistivity ρ2, Ω·m (> 0).
    pub rho_wire_ohm_m: &'a [f64],
}

/// Which relation turns the a-spot voltage into a temperature.
#[derive(Clone, Debug, PartialEq)]
pub enum TemperatureModel {
    /// Wiedemann–Franz closed form, eq. 9 (the paper).
    WiedemannFranz,
    /// Full Kohlrausch integral, eq. 3, with a tabulated conductor.
    Kohlrausch(super::kohlrausch::ConductivityTable),
}

impl SpotSeries<'_> {
    fn validate(&self) -> Result<usize> {
        let n = self.current_a.len();
        let named = [
            ("force_n", self.force_n),
            ("n_spots", self.n_spots),
            ("hardness_pa", self.hardness_pa),
            ("rho_strip_ohm_m", self.rho_strip_ohm_m),
            ("rho_wire_ohm_m", self.rho_wire_ohm_m),
        ];
        for (name, s) in named {
            check::same_length("current_a", n, name, s.len())?;
        }
        check::non_negative_series("current_a", self.current_a, "A")?;
        for k in 0..n {
            check::positive(&format!("force_n[{k}]"), self.force_n[k], "N")?;
            check::within(
                &format!("n_spots[{k}]"),
                self.n_spots[k],
                1.0,
                f64::INFINITY,
                "-",
            )?;
            check::positive(&format!("hardness_pa[{k}]"), self.hardness_pa[k], "Pa")?;
            check::positive(
                &format!("rho_strip_ohm_m[{k}]"),
                self.rho_strip_ohm_m[k],
                "ohm*m",
            )?;
            check::positive(
                &format!("rho_wire_ohm_m[{k}]"),
                self.rho_wire_ohm_m[k],
                "ohm*m",
            )?;
        }
        Ok(n)
    }

    fn pair(&self, k: usize) -> ContactPair {
        ContactPair {
            hardness_pa: self.hardness_pa[k],
            rho_strip_ohm_m: self.rho_strip_ohm_m[k],
            rho_wire_ohm_m: self.rho_wire_ohm_m[k],
            boiling_k: f64::INFINITY,
        }
    }
}

/// θm element-wise (eq. 9, or eq. 3 with [`TemperatureModel::Kohlrausch`]), validating every
/// input; the error names the first offending element.
pub fn spot_temperatures_k(
    series: &SpotSeries<'_>,
    constants: &SparkConstants,
    model: &TemperatureModel,
) -> Result<Vec<f64>> {
    constants.validate()?;
    let n = series.validate()?;
    (0..n)
        .map(|k| {
            let (i, f, m, pair) = (
                series.current_a[k],
                series.force_n[k],
                series.n_spots[k],
                series.pair(k),
            );
            let theta = match model {
                TemperatureModel::WiedemannFranz => spot_temperature_k(i, f, m, &pair, constants),
                // A contact voltage beyond f64 is reported against the input that caused it.
                TemperatureModel::Kohlrausch(table) => {
                    match table.spot_temperature_k(i, f, m, &pair, constants) {
                        Err(Error::OutOfRange { parameter, .. }) if parameter == "voltage_v" => {
                            f64::INFINITY
                        }
                        other => other?,
                    }
                }
            };
            finite_temperature(k, theta, series, constants)
        })
        .collect()
}

/// θm beyond the range of f64 (e.g. F = 1e-300 N or I = 1e300 A) is an error naming the input.
fn finite_temperature(
    k: usize,
    theta_k: f64,
    s: &SpotSeries<'_>,
    c: &SparkConstants,
) -> Result<f64> {
    if theta_k.is_finite() {
        return Ok(theta_k);
    }
    let names = [
        "current_a",
        "force_n",
        "n_spots",
        "hardness_pa",
        "rho_strip_ohm_m",
        "rho_wire_ohm_m",
    ]
    .map(|n| format!("{n}[{k}]"));
    check::finite_result(
        &format!("spot_temperature_k[{k}]"),
        theta_k,
        &[
            (&names[0], s.current_a[k], "A", 100.0),
            (&names[1], s.force_n[k], "N", 100.0),
            (&names[2], s.n_spots[k], "-", 11.5),
            (&names[3], s.hardness_pa[k], "Pa", 3.6e8),
            (&names[4], s.rho_strip_ohm_m[k], "ohm*m", 7e-6),
            (&names[5], s.rho_wire_ohm_m[k], "ohm*m", 2.4e-8),
            ("lorenz", c.lorenz, "V^2/K^2", 2.5e-8),
            ("mu", c.mu, "-", 0.85),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::super::aspot;
    use super::*;

    fn rig() -> ContactPair {
        ContactPair {
            hardness_pa: 359e6,
            rho_strip_ohm_m: 7e-6,
            rho_wire_ohm_m: 2.39e-8,
            boiling_k: 2835.0,
        }
    }

    /// Reference notes §3.5: θm for n = 11.5 at F = 30 N and I = 12/36/60 A is 313/442/624 K,
    /// at F = 130 N and I = 60 A 395 K (hand calculation with the paper's constants).
    #[test]
    fn matches_reference_hand_values() {
        let c = SparkConstants::default();
        for (i, f, theta) in [
            (12.0, 30.0, 313.0),
            (36.0, 30.0, 442.0),
            (60.0, 30.0, 624.0),
            (60.0, 130.0, 395.0),
        ] {
            let t = spot_temperature_k(i, f, 11.5, &rig(), &c);
            assert!((t - theta).abs() < 0.6, "θm({i} A, {f} N) = {t}");
        }
    }

    /// Eq. 9 = eq. 6 with eq. 8 = WF of the eq. 4 voltage: three routes, one number.
    #[test]
    fn eq6_eq9_and_voltage_route_agree() {
        let c = SparkConstants::default();
        let p = ContactPair::paper();
        let (i, f, n) = (300.0, 40.0, 11.0);
        let t9 = spot_temperature_k(i, f, n, &p, &c);
        let j = aspot::current_density_a_m2(i, f, p.hardness_pa, c.mu);
        let t6 = spot_temperature_from_density_k(j, i, n, p.rho_sum_ohm_m(), &c);
        let v = aspot::spot_voltage_v(i, f, n, p.hardness_pa, c.mu, p.rho_sum_ohm_m());
        let tv = spot_temperature_from_voltage_k(v, &c);
        assert!((t9 - t6).abs() < 1e-9 * t9 && (t9 - tv).abs() < 1e-9 * t9);
    }

    /// Reference notes §1.5: I_c at F = 100 N, H = 359 MPa, n = 11.5 is 561 A; I_c ∝ √n
    /// (n = 3 → 286 A, n = 20 → 739 A); CuMg0.5 (1471 MPa) at 70 N → 232 A.
    #[test]
    fn threshold_current_matches_reference() {
        let c = SparkConstants::default();
        for (n, ic) in [(11.5, 561.0), (3.0, 286.0), (20.0, 739.0)] {
            let i = threshold_current_a(100.0, n, &rig(), &c);
            assert!((i - ic).abs() < 1.0, "I_c(n = {n}) = {i}");
        }
        let cumg = ContactPair {
            hardness_pa: 1471e6,
            rho_wire_ohm_m: 2.781e-8,
            ..rig()
        };
        assert!((threshold_current_a(70.0, 11.5, &cumg, &c) - 232.0).abs() < 1.0);
    }

    /// At the threshold current the spot is exactly at the boiling point, and the critical
    /// count is exactly the count used.
    #[test]
    fn thresholds_are_consistent() {
        let c = SparkConstants::default();
        let p = ContactPair::paper();
        let ic = threshold_current_a(80.0, 12.0, &p, &c);
        assert!((spot_temperature_k(ic, 80.0, 12.0, &p, &c) - p.boiling_k).abs() < 1e-9);
        assert!((critical_spot_count(ic, 80.0, &p, &c) - 12.0).abs() < 1e-9);
    }
}
