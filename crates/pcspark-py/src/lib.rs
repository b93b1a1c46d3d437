//! pcspark._core: the thin pyo3 layer over pcspark-core. It converts types and errors and
//! releases the GIL around heavy work; it holds no physics. One file per core concept.

mod arc;
mod dynamics;
mod errors;
mod grid;
mod spark;
mod wear;
mod wind;

use pcspark_core::limits as l;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The core's size limits (`pcspark_core::limits`), so that Python checks the same numbers
/// before converting an integer.
fn limits(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("voltage_points", l::MAX_VOLTAGE_POINTS)?;
    d.set_item("repetitions", l::MAX_REPETITIONS)?;
    d.set_item("threads", l::MAX_THREADS)?;
    d.set_item("dynamics_steps", l::MAX_DYNAMICS_STEPS)?;
    d.set_item("wire_elements", l::MAX_WIRE_ELEMENTS)?;
    d.set_item("elasticity_positions", l::MAX_ELASTICITY_POSITIONS)?;
    d.set_item("grid_steps", l::MAX_GRID_STEPS)?;
    d.set_item("grid_samples", l::MAX_GRID_SAMPLES)?;
    d.set_item("wind_samples", l::MAX_WIND_SAMPLES)?;
    d.set_item("wind_positions", l::MAX_WIND_POSITIONS)?;
    d.set_item("wind_frequencies", l::MAX_WIND_FREQUENCIES)?;
    d.set_item("arc_steps", pcspark_core::arc::MAX_ARC_STEPS)?;
    Ok(d)
}

/// The private extension module `pcspark._core`.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("LIMITS", limits(m.py())?)?;
    spark::register(m)?;
    arc::register(m)?;
    wind::register(m)?;
    grid::register(m)?;
    dynamics::register(m)?;
    wear::register(m)?;
    Ok(())
}
