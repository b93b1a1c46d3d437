//! The spark-discharge model of the paper (section 2, Figure 13, eq. 1–10 and 15–16).
//!
//! | paper symbol | code name | unit |
//! |---|---|---|
//! | I | `current_a` | A |
//! | F | `force_n` | N |
//! | n | `n_spots` | - |
//! | H | `hardness_pa` | Pa |
//! | ρ1, ρ2 | `rho_strip_ohm_m`, `rho_wire_ohm_m` | Ω·m |
//! | μ | `mu` (Holm's pressure factor, ≤ 1) | - |
//! | L | `lorenz` | V²/K² |
//! | θ0, θm, θG | `theta0_k`, spot temperature, `boiling_k` | K |

pub mod aspot;
pub mod kohlrausch;
pub mod rate;
pub mod spots;
pub mod temperature;
pub mod voltage;

use crate::check;
use crate::error::{Error, Result};
use crate::materials::{StripMaterial, WireMaterial};

/// The static parameters P_s of Figure 13.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SparkConstants {
    /// Hardness reduction constant μ of eq. 8 (paper: 0.85). The contact area is F/(μH).
    pub mu: f64,
    /// Lorenz constant L of the Wiedemann–Franz law, V²/K². The paper prints 2.54e-8; the
    /// Sommerfeld value is 2.44e-8 (the printed value is likely a transposition of 2.45e-8).
    pub lorenz: f64,
    /// Bulk temperature θ0, K (paper: 293.15).
    pub theta0_k: f64,
}

impl Default for SparkConstants {
    fn default() -> Self {
        SparkConstants {
            mu: 0.85,
            lorenz: 2.54e-8,
            theta0_k: 293.15,
        }
    }
}

impl SparkConstants {
    /// Check every constant.
    pub fn validate(&self) -> Result<()> {
        check::within("mu", self.mu, f64::MIN_POSITIVE, 1.0, "-")?;
        // Lorenz numbers of metals lie within 1e-8–1e-7 V²/K²; a decade of margin each side.
        check::within("lorenz", self.lorenz, 1e-9, 1e-6, "V^2/K^2")?;
        // A bulk temperature, K: above absolute zero, below any contact material's boiling point.
        check::within("theta0_k", self.theta0_k, 1.0, 1e4, "K")?;
        Ok(())
    }
}

/// The material pair in contact: strip (pantograph) and contact wire (catenary).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactPair {
    /// Hardness H of the softer member, Pa.
    pub hardness_pa: f64,
    /// Strip resistivity ρ1, Ω·m.
    pub rho_strip_ohm_m: f64,
    /// Contact-wire resistivity ρ2, Ω·m.
    pub rho_wire_ohm_m: f64,
    /// Boiling point θG of the contact-wire material, K.
    pub boiling_k: f64,
}

impl ContactPair {
    /// The pair of a named wire and strip.
    pub fn new(wire: &WireMaterial, strip: &StripMaterial) -> Self {
        ContactPair {
            hardness_pa: wire.hardness_pa,
            rho_strip_ohm_m: strip.resistivity_ohm_m,
            rho_wire_ohm_m: wire.resistivity_ohm_m,
            boiling_k: wire.boiling_k,
        }
    }

    /// The paper's study case: H = 360 MPa, ρ1 = 7e-6 Ω·m, ρ2 = 2.39e-8 Ω·m, θG = 2835 K.
    pub fn paper() -> Self {
        ContactPair {
            hardness_pa: 360e6,
            rho_strip_ohm_m: 7e-6,
            rho_wire_ohm_m: 2.39e-8,
            boiling_k: 2835.0,
        }
    }

    /// ρ1 + ρ2, Ω·m.
    pub fn rho_sum_ohm_m(&self) -> f64 {
        self.rho_strip_ohm_m + self.rho_wire_ohm_m
    }

    /// Check every value, and that the boiling point lies above the bulk temperature.
    pub fn validate(&self, constants: &SparkConstants) -> Result<()> {
        check::positive("hardness_pa", self.hardness_pa, "Pa")?;
        check::positive("rho_strip_ohm_m", self.rho_strip_ohm_m, "ohm*m")?;
        check::positive("rho_wire_ohm_m", self.rho_wire_ohm_m, "ohm*m")?;
        if !(self.boiling_k.is_finite() && self.boiling_k > constants.theta0_k) {
            return Err(Error::out_of_range(
                "boiling_k",
                self.boiling_k,
                format!("({}, inf) (above theta0_k)", constants.theta0_k),
                "K",
            ));
        }
        Ok(())
    }
}
