//! a-spot geometry and constriction resistance (paper eq. 1, 2, 4, 5, 7, 8).
//!
//! Holm's model: n equal, non-interacting circular a-spots share the force and the current. The
//! hardness H, reduced by μ under high current (eq. 8), sets the real contact area F/(μH).

use crate::check;
use crate::error::Result;
use std::f64::consts::PI;

/// Constriction resistance of one circular a-spot of radius `a_m` in one material, eq. 1:
/// R = ρ/(2a).
pub fn single_spot_resistance_ohm(rho_ohm_m: f64, a_m: f64) -> f64 {
    rho_ohm_m / (2.0 * a_m)
}

/// Constriction resistance of one a-spot between two materials, eq. 2: R = (ρ1 + ρ2)/(4a).
pub fn pair_spot_resistance_ohm(rho_sum_ohm_m: f64, a_m: f64) -> f64 {
    rho_sum_ohm_m / (4.0 * a_m)
}

/// a-spot radius from force, eq. 7 with the hardness reduction of eq. 8: n π a² = F/(μH).
pub fn spot_radius_m(force_n: f64, n_spots: f64, hardness_pa: f64, mu: f64) -> f64 {
    (force_n / (n_spots * PI * mu * hardness_pa)).sqrt()
}

/// Current density in each a-spot, eq. 8: J = μ I H / F (A/m²).
pub fn current_density_a_m2(current_a: f64, force_n: f64, hardness_pa: f64, mu: f64) -> f64 {
    mu * current_a * hardness_pa / force_n
}

/// Contact resistance of n a-spots in parallel, R_n / n with eq. 2 and eq. 7–8, Ω.
pub fn contact_resistance_ohm(
    force_n: f64,
    n_spots: f64,
    hardness_pa: f64,
    mu: f64,
    rho_sum_ohm_m: f64,
) -> f64 {
    let a = spot_radius_m(force_n, n_spots, hardness_pa, mu);
    pair_spot_resistance_ohm(rho_sum_ohm_m, a) / n_spots
}

/// [`contact_resistance_ohm`] element-wise over equal-length series, validating every element
/// (the error names the first offending one); a result beyond the range of f64 (e.g. n = 1e300)
/// is an error naming the input.
pub fn contact_resistances_ohm(
    force_n: &[f64],
    n_spots: &[f64],
    hardness_pa: &[f64],
    rho_strip_ohm_m: &[f64],
    rho_wire_ohm_m: &[f64],
    mu: f64,
) -> Result<Vec<f64>> {
    check::within("mu", mu, f64::MIN_POSITIVE, 1.0, "-")?;
    let n = force_n.len();
    check::same_length("force_n", n, "n_spots", n_spots.len())?;
    check::same_length("force_n", n, "hardness_pa", hardness_pa.len())?;
    check::same_length("force_n", n, "rho_strip_ohm_m", rho_strip_ohm_m.len())?;
    check::same_length("force_n", n, "rho_wire_ohm_m", rho_wire_ohm_m.len())?;
    (0..n)
        .map(|k| {
            let name = |n: &str| format!("{n}[{k}]");
            let f = check::positive(&name("force_n"), force_n[k], "N")?;
            let m = check::within(&name("n_spots"), n_spots[k], 1.0, f64::INFINITY, "-")?;
            let h = check::positive(&name("hardness_pa"), hardness_pa[k], "Pa")?;
            let r1 = check::positive(&name("rho_strip_ohm_m"), rho_strip_ohm_m[k], "ohm*m")?;
            let r2 = check::positive(&name("rho_wire_ohm_m"), rho_wire_ohm_m[k], "ohm*m")?;
            let r = contact_resistance_ohm(f, m, h, mu, r1 + r2);
            if r.is_finite() {
                return Ok(r);
            }
            let names = [
                "force_n",
                "n_spots",
                "hardness_pa",
                "rho_strip_ohm_m",
                "rho_wire_ohm_m",
            ]
            .map(name);
            check::finite_result(
                &name("contact_resistance_ohm"),
                r,
                &[
                    (&names[0], f, "N", 100.0),
                    (&names[1], m, "-", 11.5),
                    (&names[2], h, "Pa", 3.6e8),
                    (&names[3], r1, "ohm*m", 7e-6),
                    (&names[4], r2, "ohm*m", 2.4e-8),
                    ("mu", mu, "-", 0.85),
                ],
            )
        })
        .collect()
}

/// Voltage across the contact (and across each parallel a-spot), eq. 4: V = (ρ1+ρ2) I/(4 n a).
pub fn spot_voltage_v(
    current_a: f64,
    force_n: f64,
    n_spots: f64,
    hardness_pa: f64,
    mu: f64,
    rho_sum_ohm_m: f64,
) -> f64 {
    current_a * contact_resistance_ohm(force_n, n_spots, hardness_pa, mu, rho_sum_ohm_m)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference notes §3.5 (paper Table 8 inputs: μ = 0.85, n = 11.5, H = 359 MPa,
    /// ρ1 + ρ2 = 7e-6 + 2.39e-8 Ω·m): a-spot radius and Holm resistance versus force.
    #[test]
    fn radius_and_resistance_match_reference_table() {
        let rho = 7e-6 + 2.39e-8;
        let table = [(30.0, 52.2, 2.93), (70.0, 79.7, 1.92), (130.0, 108.6, 1.41)];
        for (f, a_um, r_mohm) in table {
            let a = spot_radius_m(f, 11.5, 359e6, 0.85) * 1e6;
            let r = contact_resistance_ohm(f, 11.5, 359e6, 0.85, rho) * 1e3;
            assert!((a - a_um).abs() < 0.06, "a({f}) = {a}");
            assert!((r - r_mohm).abs() < 0.006, "R({f}) = {r}");
        }
    }

    /// Eq. 5 and eq. 7/8 are the same statement: J = I/(nπa²) with the eq. 7 radius.
    #[test]
    fn current_density_consistent_with_radius() {
        let (i, f, n, h, mu) = (250.0, 90.0, 9.0, 1.1e9, 0.85);
        let a = spot_radius_m(f, n, h, mu);
        let j5 = i / (n * PI * a * a);
        let j8 = current_density_a_m2(i, f, h, mu);
        assert!((j5 - j8).abs() / j8 < 1e-12);
    }

    /// Equal materials on both sides (ρ1 = ρ2 = ρ): eq. 2 reduces to eq. 1.
    #[test]
    fn pair_resistance_reduces_to_single_material() {
        let (rho, a) = (1.7e-8, 5e-5);
        let r2 = pair_spot_resistance_ohm(2.0 * rho, a);
        assert!((r2 - single_spot_resistance_ohm(rho, a)).abs() < 1e-18);
    }
}
