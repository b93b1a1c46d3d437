//! Bindings of `pcspark_core::wind`.

use crate::errors::PyPcResult;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1};
use pcspark_core::wind::{self, WindConditions, WindField, WindSampling, WireAerodynamics};
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn conditions(
    mean_speed_m_s: f64,
    attack_angle_rad: f64,
    height_m: f64,
    roughness_m: f64,
    coherence_decay: f64,
) -> WindConditions {
    WindConditions {
        mean_speed_m_s,
        attack_angle_rad,
        height_m,
        roughness_m,
        coherence_decay,
    }
}

fn rows_to_array<'py>(py: Python<'py>, rows: Vec<Vec<f64>>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    Ok(PyArray2::from_vec2(py, &rows)?)
}

/// Turbulent wind u, w at `positions_m` over `steps` samples of `dt_s` (spectral representation).
#[pyfunction]
#[pyo3(signature = (positions_m, *, mean_speed_m_s, attack_angle_rad, height_m, roughness_m, coherence_decay, frequencies, cutoff_hz, dt_s, steps, seed))]
#[allow(clippy::too_many_arguments)]
fn wind_field<'py>(
    py: Python<'py>,
    positions_m: PyReadonlyArray1<'py, f64>,
    mean_speed_m_s: f64,
    attack_angle_rad: f64,
    height_m: f64,
    roughness_m: f64,
    coherence_decay: f64,
    frequencies: usize,
    cutoff_hz: f64,
    dt_s: f64,
    steps: usize,
    seed: u64,
) -> PyPcResult<Bound<'py, PyDict>> {
    let c = conditions(
        mean_speed_m_s,
        attack_angle_rad,
        height_m,
        roughness_m,
        coherence_decay,
    );
    let sampling = WindSampling {
        frequencies,
        cutoff_hz,
        dt_s,
        steps,
        seed,
    };
    let x = positions_m.as_slice()?;
    let field = py.detach(|| WindField::generate(&c, x, &sampling))?;
    let d = PyDict::new(py);
    d.set_item("u_m_s", rows_to_array(py, field.u_m_s)?)?;
    d.set_item("w_m_s", rows_to_array(py, field.w_m_s)?)?;
    d.set_item("friction_velocity_m_s", c.friction_velocity_m_s())?;
    Ok(d)
}

/// Two spectra on the same frequencies: along-wind and vertical.
type SpectrumPair<'py> = (
    Bound<'py, numpy::PyArray1<f64>>,
    Bound<'py, numpy::PyArray1<f64>>,
);

/// Kaimal and Panofsky spectra at `frequency_hz` (one-sided, m²/s² per Hz).
#[pyfunction]
#[pyo3(signature = (frequency_hz, *, mean_speed_m_s, height_m, roughness_m))]
fn wind_spectra<'py>(
    py: Python<'py>,
    frequency_hz: PyReadonlyArray1<'py, f64>,
    mean_speed_m_s: f64,
    height_m: f64,
    roughness_m: f64,
) -> PyPcResult<SpectrumPair<'py>> {
    let c = conditions(mean_speed_m_s, 0.0, height_m, roughness_m, 16.0);
    c.validate()?;
    let f = frequency_hz.as_slice()?;
    pcspark_core::check::finite_series("frequency_hz", f)?;
    let su: Vec<f64> = f.iter().map(|&n| c.along_wind_psd(n)).collect();
    let sw: Vec<f64> = f.iter().map(|&n| c.vertical_psd(n)).collect();
    Ok((su.into_pyarray(py), sw.into_pyarray(py)))
}

/// Quasi-steady buffeting force per unit length (lateral, vertical), N/m.
#[pyfunction]
#[pyo3(signature = (u_m_s, w_m_s, *, mean_speed_m_s, attack_angle_rad, diameter_m, drag_coefficient, lift_coefficient))]
#[allow(clippy::too_many_arguments)]
fn buffeting_force(
    u_m_s: f64,
    w_m_s: f64,
    mean_speed_m_s: f64,
    attack_angle_rad: f64,
    diameter_m: f64,
    drag_coefficient: f64,
    lift_coefficient: f64,
) -> PyPcResult<(f64, f64)> {
    let c = conditions(mean_speed_m_s, attack_angle_rad, 10.0, 0.05, 16.0);
    c.validate()?;
    pcspark_core::check::positive("diameter_m", diameter_m, "m")?;
    pcspark_core::check::non_negative("drag_coefficient", drag_coefficient, "-")?;
    let wire = WireAerodynamics {
        diameter_m,
        drag_coefficient,
        lift_coefficient,
    };
    Ok(wind::buffeting_force_n_m(&c, &wire, u_m_s, w_m_s))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(wind_field, m)?)?;
    m.add_function(wrap_pyfunction!(wind_spectra, m)?)?;
    m.add_function(wrap_pyfunction!(buffeting_force, m)?)?;
    Ok(())
}
