//! Stated size limits, checked before anything is allocated or started, so that no input can
//! exhaust memory, start thousands of threads or ask for centuries of simulated time. Each limit
//! is far above what a study needs (docs/validation.md, "Input validation") and appears in the
//! error message.

use crate::error::{Error, Result};

/// Points of one ΔU_m cycle (eq. 10, Figure 8): 2 × 8 bytes each.
pub const MAX_VOLTAGE_POINTS: u64 = 10_000_000;
/// Monte Carlo repetitions of one spark-rate run (one spark count of 8 bytes each).
pub const MAX_REPETITIONS: u64 = 10_000_000;
/// Worker threads of one spark-rate run.
pub const MAX_THREADS: u64 = 256;
/// Time steps of one dynamics run (duration / Δt): every step records a few values per
/// pantograph and per support.
pub const MAX_DYNAMICS_STEPS: f64 = 2_000_000.0;
/// Elements of one wire of the catenary mesh (spans × span length / element length).
pub const MAX_WIRE_ELEMENTS: f64 = 200_000.0;
/// Positions of one static elasticity curve (one nonlinear static solve each).
pub const MAX_ELASTICITY_POSITIONS: u64 = 10_000;
/// RK4 steps of one vehicle–grid run (max_duration_s × frequency × steps per cycle).
pub const MAX_GRID_STEPS: f64 = 1e9;
/// Recorded samples of one vehicle–grid run (max_duration_s × frequency × samples per cycle).
pub const MAX_GRID_SAMPLES: f64 = 50_000_000.0;
/// Positions × time steps of one tabulated wind field (u and w, 8 bytes each).
pub const MAX_WIND_SAMPLES: f64 = 50_000_000.0;
/// Positions of one wind field (the coherence Cholesky factor is positions² per frequency).
pub const MAX_WIND_POSITIONS: u64 = 5_000;
/// Frequency lines of one wind field.
pub const MAX_WIND_FREQUENCIES: u64 = 1 << 20;

/// `value` must lie in `[lo, max]` (a count or a size); the limit is in the message.
pub fn count(parameter: &str, value: u64, lo: u64, max: u64) -> Result<u64> {
    if (lo..=max).contains(&value) {
        Ok(value)
    } else {
        Err(Error::out_of_range(
            parameter,
            value as f64,
            format!("[{lo}, {max}] (size limit)"),
            "-",
        ))
    }
}

/// A derived size (`what`, e.g. "time steps") computed from `parameter` must not exceed `max`.
pub fn size(parameter: &str, value: f64, unit: &str, what: &str, n: f64, max: f64) -> Result<()> {
    if n.is_finite() && n <= max {
        Ok(())
    } else {
        Err(Error::out_of_range(
            parameter,
            value,
            format!("values giving at most {max:e} {what} (this one gives {n:.3e})"),
            unit,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_outside_the_limit_name_it() {
        assert_eq!(count("n_points", 10, 2, 100), Ok(10));
        let e = count("n_points", u64::MAX, 2, 100).unwrap_err().to_string();
        assert!(
            e.contains("n_points") && e.contains("[2, 100] (size limit)"),
            "{e}"
        );
        let e = size("speed_kmh", 1e-300, "km/h", "time steps", 1e305, 1e6)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("speed_kmh = 1e-300 km/h") && e.contains("1e6 time steps"),
            "{e}"
        );
        assert!(size("x", 1.0, "m", "nodes", f64::NAN, 1.0).is_err());
    }
}
