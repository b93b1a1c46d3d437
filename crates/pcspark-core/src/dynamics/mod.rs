//! Pantograph–catenary dynamics (seed paper section 3.1, eq. 11–12, Table 1): a
//! nonlinear 3-D finite-element catenary found in static equilibrium by shape-finding, lumped-mass
//! pantographs, penalty contact at the moving contact point, Newmark integration with modified
//! Newton iterations, and the EN 50318 statistics of the contact force.
//!
//! Modules, one per concept: [`config`] (TOML data), [`defect_config`] (defects), [`line`] and
//! [`line_config`] (spans and supports along the line), [`element`] (cable, dropper, bending),
//! [`structure`] (FE assembly), [`catenary`] (mesh, shape-finding), [`statics`] (Newton statics,
//! elasticity), [`pantograph`] (eq. 11), [`contact`], [`irregularity`] (eq. 17),
//! [`integrator`] (Newmark), [`linear`] (linearised cables), [`simulate`] (one run), [`filter`]
//! and [`en50318`] (statistics), [`wind_config`] and [`aero`] (wind on the wires).

pub mod aero;
mod band;
pub mod catenary;
pub mod config;
pub mod contact;
pub mod defect_config;
pub mod element;
pub mod en50318;
pub mod filter;
pub mod integrator;
pub mod irregularity;
pub mod line;
pub mod line_config;
pub mod linear;
pub mod pantograph;
pub mod simulate;
pub mod sparse;
pub mod statics;
pub mod structure;
pub mod travelling_window;
pub mod travelling_window_config;
pub mod wind_config;
pub mod window_cuts;

pub use config::Config;
pub use simulate::{
    Batch, Model, Run, RunOutput, build_models, factor_groups, simulate, simulate_many,
};
pub use travelling_window::{WindowedOutput, WindowedRun};
