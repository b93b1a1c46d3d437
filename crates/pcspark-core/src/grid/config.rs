//! The whole vehicle–grid configuration, read from TOML (`pcspark grid CONFIG.toml`). Unknown
//! keys are errors naming their path; every value is range-checked before the run.

use super::driver::DriverConfig;
use super::motor::MotorConfig;
use super::network::NetworkConfig;
use super::rectifier::{RectifierConfig, TransformerConfig};
use super::vehicle::VehicleConfig;
use crate::check;
use crate::error::{Error, Result};
use crate::limits;
use serde::{Deserialize, Serialize};

/// Integration and output settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationConfig {
    /// Fixed RK4 steps per supply cycle (200 → 100 µs at 50 Hz).
    pub steps_per_cycle: usize,
    /// Recorded samples per supply cycle; must divide `steps_per_cycle`.
    pub samples_per_cycle: usize,
    /// Route position of the train at t = 0, m from the substation.
    pub start_position_m: f64,
    /// The run stops with an error if the schedule has not finished by then, s.
    pub max_duration_s: f64,
}

impl SimulationConfig {
    fn validate(&self) -> Result<()> {
        check::within(
            "simulation.steps_per_cycle",
            self.steps_per_cycle as f64,
            40.0,
            20000.0,
            "-",
        )?;
        check::within(
            "simulation.samples_per_cycle",
            self.samples_per_cycle as f64,
            1.0,
            self.steps_per_cycle as f64,
            "-",
        )?;
        if self.steps_per_cycle % self.samples_per_cycle != 0 {
            return Err(Error::Config {
                path: "simulation.samples_per_cycle".into(),
                message: format!(
                    "{} does not divide steps_per_cycle = {}",
                    self.samples_per_cycle, self.steps_per_cycle
                ),
            });
        }
        check::non_negative("simulation.start_position_m", self.start_position_m, "m")?;
        check::within(
            "simulation.max_duration_s",
            self.max_duration_s,
            1.0,
            86400.0,
            "s",
        )?;
        Ok(())
    }
}

impl GridConfig {
    /// The run's RK4 steps and recorded samples, bounded by `max_duration_s`, within
    /// [`limits::MAX_GRID_STEPS`] and [`limits::MAX_GRID_SAMPLES`] before anything starts.
    fn validate_size(&self) -> Result<()> {
        let sim = &self.simulation;
        let cycles = sim.max_duration_s * self.network.frequency_hz;
        let (name, value) = ("simulation.max_duration_s", sim.max_duration_s);
        let steps = cycles * sim.steps_per_cycle as f64;
        limits::size(name, value, "s", "RK4 steps", steps, limits::MAX_GRID_STEPS)?;
        let samples = cycles * sim.samples_per_cycle as f64;
        limits::size(
            name,
            value,
            "s",
            "recorded samples",
            samples,
            limits::MAX_GRID_SAMPLES,
        )
    }
}

/// Everything a vehicle–grid run needs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridConfig {
    /// Integration and output.
    pub simulation: SimulationConfig,
    /// AT traction network.
    pub network: NetworkConfig,
    /// Train mechanics and effort limits.
    pub vehicle: VehicleConfig,
    /// Transformer and high-voltage path.
    pub transformer: TransformerConfig,
    /// 4QC, TDCC and DC link.
    pub rectifier: RectifierConfig,
    /// Traction motor and its control.
    pub motor: MotorConfig,
    /// Speed schedule.
    pub driver: DriverConfig,
}

impl GridConfig {
    /// Parses TOML text; syntax errors and unknown keys become [`Error::Config`] with the path.
    pub fn from_toml(text: &str) -> Result<Self> {
        let cfg: GridConfig = crate::toml_file::from_toml(text)?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// Checks every section and the schedule against the vehicle.
    pub fn validate(&self) -> Result<()> {
        self.simulation.validate()?;
        self.network.validate()?;
        self.validate_size()?;
        self.vehicle.validate()?;
        self.transformer.validate()?;
        self.rectifier.validate()?;
        self.motor.validate()?;
        self.driver.validate(&self.vehicle)
    }
}
