//! One pantograph–catenary run: the assembled [`Model`] (catenary, pantographs, constant system
//! matrices and the one factorisation of K_eff) and the stepping [`Run`] that records the
//! contact force of every pantograph, support uplifts and dropper slackening; and a [`Batch`]
//! of runs that share one factorisation, stepped in lock-step.
//!
//! One file per part: [`model`] (the immutable model) and [`setup`] (its checks, initial state
//! and system matrices), [`residual`] (equations of motion and contact), [`stability`] (the
//! one-pass stability bound), [`free_dofs`], [`factor`] (the solves with K_eff, at once or
//! side by side across a batch), [`run`] (the run in progress, recording each step),
//! [`stepping`] (the converged and the one-pass step), [`output`] (the records) and [`batch`].

mod batch;
mod factor;
mod free_dofs;
mod model;
mod output;
mod residual;
mod run;
mod setup;
mod stability;
mod stepping;

pub use batch::{Batch, build_models, factor_groups, simulate_many};
pub use model::{LinePart, Model};
pub use output::RunOutput;
pub use run::Run;
pub(crate) use setup::monitor_positions_m;

use crate::dynamics::config::Config;
use crate::error::Result;

/// Build the model and run it to the end.
pub fn simulate(config: &Config, speed_m_s: f64) -> Result<(Model, RunOutput)> {
    let model = Model::new(config, speed_m_s)?;
    let out = Run::new(&model)?.finish()?;
    Ok((model, out))
}
