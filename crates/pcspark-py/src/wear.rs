//! Bindings of `pcspark_core::wear`.

use crate::arc::{PyArcModel, arc_series};
use crate::errors::PyPcResult;
use crate::spark::PySparkModel;
use numpy::{IntoPyArray, PyReadonlyArray1};
use pcspark_core::spark::rate::Repetitions;
use pcspark_core::wear::{self, BurningInterval, WearParameters};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Friction work and Joule heat per sample of a series, the arcs given by their repetition,
/// start and duration (`pcspark_core::wear::energies`), as a dict of arrays.
#[pyfunction]
#[pyo3(signature = (spark, arc, force_n, current_a, gap_m, position_m, arc_repetition,
    arc_start_s, arc_duration_s, *, start_s, dt_s, speed_m_s, seed, first, count,
    friction_coefficient, n_threads=None))]
#[allow(clippy::too_many_arguments)]
fn wear_energies<'py>(
    py: Python<'py>,
    spark: PyRef<'py, PySparkModel>,
    arc: PyRef<'py, PyArcModel>,
    force_n: PyReadonlyArray1<'py, f64>,
    current_a: PyReadonlyArray1<'py, f64>,
    gap_m: Option<PyReadonlyArray1<'py, f64>>,
    position_m: Option<PyReadonlyArray1<'py, f64>>,
    arc_repetition: PyReadonlyArray1<'py, u64>,
    arc_start_s: PyReadonlyArray1<'py, f64>,
    arc_duration_s: PyReadonlyArray1<'py, f64>,
    start_s: f64,
    dt_s: f64,
    speed_m_s: f64,
    seed: u64,
    first: u64,
    count: u64,
    friction_coefficient: f64,
    n_threads: Option<usize>,
) -> PyPcResult<Bound<'py, PyDict>> {
    let series = arc_series(
        (start_s, dt_s, speed_m_s),
        &force_n,
        &current_a,
        &gap_m,
        &position_m,
    )?;
    let (rep, start, duration) = (
        arc_repetition.as_slice()?,
        arc_start_s.as_slice()?,
        arc_duration_s.as_slice()?,
    );
    pcspark_core::check::same_length("arc_repetition", rep.len(), "arc_start_s", start.len())?;
    pcspark_core::check::same_length(
        "arc_repetition",
        rep.len(),
        "arc_duration_s",
        duration.len(),
    )?;
    let arcs: Vec<BurningInterval> = (0..rep.len())
        .map(|e| BurningInterval {
            repetition: rep[e],
            start_s: start[e],
            duration_s: duration[e],
        })
        .collect();
    let reps = Repetitions { seed, first, count };
    let params = WearParameters {
        friction_coefficient,
    };
    let (model, arc_params) = (spark.model(), arc.parameters());
    let e =
        py.detach(|| wear::energies(&params, arc_params, model, &series, reps, &arcs, n_threads))?;
    let d = PyDict::new(py);
    d.set_item("friction_j", e.friction_j.into_pyarray(py))?;
    d.set_item("joule_j", e.joule_j.into_pyarray(py))?;
    d.set_item("duration_s", e.duration_s)?;
    d.set_item("distance_m", e.distance_m)?;
    Ok(d)
}

/// The core's default energy-account parameters, by keyword.
#[pyfunction]
fn wear_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item(
        "friction_coefficient",
        WearParameters::default().friction_coefficient,
    )?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(wear_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(wear_energies, m)?)
}
