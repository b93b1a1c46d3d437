//! Newmark time integration of M·ü + C·u̇ + f_int(u) = f_ext(t) + f_contact(u, t) with
//! modified Newton iterations (Newmark 1959; average acceleration β = 1/4, γ = 1/2 by default:
//! unconditionally stable, second order, no numerical damping).
//!
//! The effective stiffness K_eff = M/(β·Δt²) + γ/(β·Δt)·C + K₀ uses the tangent K₀ of the
//! static equilibrium, so it is factorised exactly once per run; each iteration evaluates the
//! exact nonlinear residual (cable geometry, slack droppers, contact) and solves with that
//! factor. The contact and the dropper slackening are thus iterated, never refactored: their
//! stiffnesses (≤ 3·10⁵ N/m) are small against the inertial term M/(β·Δt²) (≥ 10⁶ N/m at
//! Δt = 1 ms), so the iteration contracts by an order of magnitude per pass.

use crate::error::{Error, Result};

/// Newmark coefficients for one time step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Newmark {
    /// β.
    pub beta: f64,
    /// γ.
    pub gamma: f64,
    /// Δt, s.
    pub dt_s: f64,
}

impl Newmark {
    /// Coefficient of M in K_eff, 1/s².
    pub fn mass_coef(&self) -> f64 {
        1.0 / (self.beta * self.dt_s * self.dt_s)
    }

    /// Coefficient of C in K_eff, 1/s.
    pub fn damping_coef(&self) -> f64 {
        self.gamma / (self.beta * self.dt_s)
    }

    /// Acceleration and velocity at the end of the step for the end displacement `u`.
    #[inline]
    pub fn kinematics(&self, u: f64, un: f64, vn: f64, an: f64) -> (f64, f64) {
        self.coefficients().kinematics(u, un, vn, an)
    }

    /// Predicted end displacement assuming constant acceleration.
    #[inline]
    pub fn predict(&self, un: f64, vn: f64, an: f64) -> f64 {
        self.coefficients().predict(un, vn, an)
    }

    /// The step's coefficients, computed once for a loop over the degrees of freedom.
    pub fn coefficients(&self) -> Coefficients {
        let (b, g, h) = (self.beta, self.gamma, self.dt_s);
        Coefficients {
            mass: self.mass_coef(),
            velocity: 1.0 / (b * h),
            acceleration: 0.5 / b - 1.0,
            dt_s: h,
            half_dt2: 0.5 * h * h,
            gamma: g,
            one_minus_gamma: 1.0 - g,
        }
    }
}

/// The Newmark relations' coefficients for one time step ([`Newmark::coefficients`]): a loop
/// over the degrees of freedom multiplies and adds only.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coefficients {
    /// 1/(β·Δt²), 1/s².
    mass: f64,
    /// 1/(β·Δt), 1/s.
    velocity: f64,
    /// 1/(2β) − 1.
    acceleration: f64,
    /// Δt, s.
    dt_s: f64,
    /// Δt²/2, s².
    half_dt2: f64,
    gamma: f64,
    one_minus_gamma: f64,
}

impl Coefficients {
    /// Acceleration a = (u − uₙ)/(β·Δt²) − vₙ/(β·Δt) − (1/(2β) − 1)·aₙ and velocity
    /// v = vₙ + Δt·((1 − γ)·aₙ + γ·a) at the end of the step for the end displacement `u`.
    #[inline(always)]
    pub fn kinematics(&self, u: f64, un: f64, vn: f64, an: f64) -> (f64, f64) {
        let a = (u - un) * self.mass - vn * self.velocity - self.acceleration * an;
        let v = vn + self.dt_s * (self.one_minus_gamma * an + self.gamma * a);
        (a, v)
    }

    /// Predicted end displacement uₙ + Δt·vₙ + Δt²/2·aₙ (constant acceleration).
    #[inline(always)]
    pub fn predict(&self, un: f64, vn: f64, an: f64) -> f64 {
        un + self.dt_s * vn + self.half_dt2 * an
    }
}

/// The state of the whole system (catenary and pantographs) at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Time, s.
    pub time_s: f64,
    /// Displacements, m.
    pub u: Vec<f64>,
    /// Velocities, m/s.
    pub v: Vec<f64>,
    /// Accelerations, m/s².
    pub a: Vec<f64>,
}

impl State {
    /// (u, v, a).
    pub fn slices(&self) -> (&[f64], &[f64], &[f64]) {
        (&self.u, &self.v, &self.a)
    }

    /// (u, v, a), mutable.
    pub fn slices_mut(&mut self) -> (&mut [f64], &mut [f64], &mut [f64]) {
        (&mut self.u, &mut self.v, &mut self.a)
    }

    /// At rest at the reference configuration.
    pub fn at_rest(dofs: usize) -> State {
        State {
            time_s: 0.0,
            u: vec![0.0; dofs],
            v: vec![0.0; dofs],
            a: vec![0.0; dofs],
        }
    }
}

/// Stop with [`Error::Diverged`] when a residual is not finite.
pub fn check_finite(time_s: f64, worst_n: f64) -> Result<()> {
    if worst_n.is_finite() {
        Ok(())
    } else {
        Err(Error::Diverged { time_s, reason: "residual force is not finite (NaN or overflow): the time step is too large or the model is unstable".into() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Undamped SDOF m ü + k u = 0 from u = 1: average acceleration conserves energy exactly and
    /// has the period error (ωΔt)²/12 (Hughes, The Finite Element Method, §9.1).
    #[test]
    fn sdof_energy_is_conserved_and_period_error_is_second_order() {
        let (m, k) = (2.0f64, 800.0f64);
        let omega = (k / m).sqrt();
        let nm = Newmark {
            beta: 0.25,
            gamma: 0.5,
            dt_s: 0.01,
        };
        let (mut u, mut v, mut a) = (1.0, 0.0, -k / m);
        let steps = 2000;
        for _ in 0..steps {
            // linear: solve (m·c0 + k) u = m·(c0 un + vn/(βh) + (1/2β − 1) an)
            let c0 = nm.mass_coef();
            let rhs = m * (c0 * u + v / (nm.beta * nm.dt_s) + (0.5 / nm.beta - 1.0) * a);
            let un = (rhs) / (m * c0 + k);
            let (an, vn) = nm.kinematics(un, u, v, a);
            u = un;
            v = vn;
            a = an;
        }
        let energy = 0.5 * m * v * v + 0.5 * k * u * u;
        assert!((energy - 0.5 * k).abs() < 1e-9 * k, "energy {energy}");
        let phase_numeric =
            (2.0 * (0.5 * omega * nm.dt_s).atan() / nm.dt_s) * nm.dt_s * steps as f64;
        let expected = (phase_numeric).cos();
        assert!((u - expected).abs() < 1e-6, "u {u} vs {expected}");
        // The numerical frequency 2/Δt·atan(ωΔt/2) is ω(1 − (ωΔt)²/12 + …).
        let rel = 1.0 - 2.0 * (0.5 * omega * nm.dt_s).atan() / (omega * nm.dt_s);
        assert!((rel - (omega * nm.dt_s).powi(2) / 12.0).abs() < 0.1 * rel);
    }
}
