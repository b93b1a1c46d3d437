//! The `[simulation.travelling_window]` table: the spans of one window of a windowed run
//! ([`super::travelling_window`]) and their checks.

use crate::check;
use crate::error::Result;
use serde::{Deserialize, Serialize};

/// `[simulation.travelling_window]`: the spans of one window.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TravellingWindowConfig {
    /// Spans recorded per window (the windows' recorded spans tile the line).
    #[serde(default = "default_spans")]
    pub spans: usize,
    /// Spans the leading pantograph runs before its recorded spans (from its pressed start at
    /// rest; the train's length is added for the trailing pantographs).
    #[serde(default = "default_run_in")]
    pub run_in_spans: usize,
    /// Spans modelled beyond the recorded ones, up to the window's anchor.
    #[serde(default = "default_run_out")]
    pub run_out_spans: usize,
}

fn default_spans() -> usize {
    8
}

fn default_run_in() -> usize {
    6
}

fn default_run_out() -> usize {
    3
}

impl Default for TravellingWindowConfig {
    fn default() -> Self {
        TravellingWindowConfig {
            spans: default_spans(),
            run_in_spans: default_run_in(),
            run_out_spans: default_run_out(),
        }
    }
}

/// Largest number of spans of each part of a window (a window is meant to be short).
const MAX_WINDOW_SPANS: f64 = 200.0;

impl TravellingWindowConfig {
    /// Check the three counts.
    pub fn validate(&self) -> Result<()> {
        let path = "simulation.travelling_window";
        check::within(
            &format!("{path}.spans"),
            self.spans as f64,
            1.0,
            MAX_WINDOW_SPANS,
            "spans",
        )?;
        check::within(
            &format!("{path}.run_in_spans"),
            self.run_in_spans as f64,
            1.0,
            MAX_WINDOW_SPANS,
            "spans",
        )?;
        check::within(
            &format!("{path}.run_out_spans"),
            self.run_out_spans as f64,
            1.0,
            MAX_WINDOW_SPANS,
            "spans",
        )?;
        Ok(())
    }
}
