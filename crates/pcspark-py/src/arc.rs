//! Bindings of `pcspark_core::arc`.

use crate::errors::PyPcResult;
use crate::spark::PySparkModel;
use numpy::{IntoPyArray, PyReadonlyArray1};
use pcspark_core::arc::voltage::{Characteristic, VoltageModel};
use pcspark_core::arc::{self, ArcParameters, ArcSeries};
use pcspark_core::spark::rate::Repetitions;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The arc model's parameters (`pcspark_core::arc::ArcParameters`), validated on construction.
#[pyclass(name = "ArcModel", module = "pcspark._core", frozen)]
pub struct PyArcModel(ArcParameters);

impl PyArcModel {
    /// The core parameters.
    pub fn parameters(&self) -> &ArcParameters {
        &self.0
    }
}

#[pymethods]
impl PyArcModel {
    #[new]
    #[pyo3(signature = (*, contact_width_m, renewal_length_m, step_s, frequency_hz, phase_rad,
        power_factor_angle_rad, supply_amplitude_v, reignition_window_s, breakdown_v,
        breakdown_field_v_m, micro_gap_m, min_current_a, falls_v, gradient_v_m, power_w,
        power_w_m, cassie_tau_s=None, mayr_tau_s=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        contact_width_m: f64,
        renewal_length_m: Option<f64>,
        step_s: f64,
        frequency_hz: f64,
        phase_rad: Option<f64>,
        power_factor_angle_rad: f64,
        supply_amplitude_v: f64,
        reignition_window_s: Option<f64>,
        breakdown_v: f64,
        breakdown_field_v_m: f64,
        micro_gap_m: f64,
        min_current_a: f64,
        falls_v: f64,
        gradient_v_m: f64,
        power_w: f64,
        power_w_m: f64,
        cassie_tau_s: Option<f64>,
        mayr_tau_s: Option<f64>,
    ) -> PyPcResult<Self> {
        let voltage_model = match (cassie_tau_s, mayr_tau_s) {
            (Some(cassie_tau_s), Some(mayr_tau_s)) => VoltageModel::Habedank {
                cassie_tau_s,
                mayr_tau_s,
            },
            _ => VoltageModel::Static,
        };
        let p = ArcParameters {
            contact_width_m,
            renewal_length_m,
            step_s,
            frequency_hz,
            phase_rad,
            power_factor_angle_rad,
            supply_amplitude_v,
            reignition_window_s,
            breakdown_v,
            breakdown_field_v_m,
            micro_gap_m,
            min_current_a,
            characteristic: Characteristic {
                falls_v,
                gradient_v_m,
                power_w,
                power_w_m,
            },
            voltage_model,
        };
        p.validate()?;
        Ok(PyArcModel(p))
    }

    /// Arc events of every repetition and their summary at `min_arc_s`, as a dict of arrays.
    #[pyo3(signature = (spark, force_n, current_a, gap_m, position_m, *, start_s, dt_s,
        speed_m_s, seed, first, count, min_arc_s, n_threads=None))]
    #[allow(clippy::too_many_arguments)]
    fn run<'py>(
        &self,
        py: Python<'py>,
        spark: PyRef<'py, PySparkModel>,
        force_n: PyReadonlyArray1<'py, f64>,
        current_a: PyReadonlyArray1<'py, f64>,
        gap_m: Option<PyReadonlyArray1<'py, f64>>,
        position_m: Option<PyReadonlyArray1<'py, f64>>,
        start_s: f64,
        dt_s: f64,
        speed_m_s: f64,
        seed: u64,
        first: u64,
        count: u64,
        min_arc_s: f64,
        n_threads: Option<usize>,
    ) -> PyPcResult<Bound<'py, PyDict>> {
        let series = arc_series(
            (start_s, dt_s, speed_m_s),
            &force_n,
            &current_a,
            &gap_m,
            &position_m,
        )?;
        let reps = Repetitions { seed, first, count };
        let model = spark.model();
        let (run, summary) = py.detach(|| {
            let run = arc::run(&self.0, model, &series, reps, n_threads)?;
            let summary = run.summary(min_arc_s)?;
            Ok::<_, pcspark_core::Error>((run, summary))
        })?;
        let d = PyDict::new(py);
        let col = |f: fn(&arc::ArcEvent) -> f64| run.events.iter().map(f).collect::<Vec<f64>>();
        d.set_item("start_s", col(|e| e.start_s).into_pyarray(py))?;
        d.set_item("x_m", col(|e| e.x_m).into_pyarray(py))?;
        d.set_item("duration_s", col(|e| e.duration_s).into_pyarray(py))?;
        d.set_item("energy_j", col(|e| e.energy_j).into_pyarray(py))?;
        d.set_item("peak_voltage_v", col(|e| e.peak_voltage_v).into_pyarray(py))?;
        let reps_col: Vec<u64> = run.events.iter().map(|e| e.repetition).collect();
        d.set_item("repetition", reps_col.into_pyarray(py))?;
        let reign: Vec<u32> = run.events.iter().map(|e| e.reignitions).collect();
        d.set_item("reignitions", reign.into_pyarray(py))?;
        let kinds: Vec<&str> = run.events.iter().map(|e| e.kind.name()).collect();
        d.set_item("kind", kinds)?;
        d.set_item("duration_total_s", run.duration_s)?;
        d.set_item("distance_m", run.distance_m)?;
        let s = PyDict::new(py);
        s.set_item("arcs", summary.arcs)?;
        s.set_item("counted_arcs", summary.counted_arcs)?;
        s.set_item("nq_pct", summary.nq_pct)?;
        s.set_item("arcs_per_km", summary.arcs_per_km)?;
        s.set_item("arc_energy_j_per_km", summary.energy_j_per_km)?;
        s.set_item("mean_arc_ms", 1e3 * summary.mean_arc_s)?;
        s.set_item("max_arc_ms", 1e3 * summary.max_arc_s)?;
        s.set_item("arc_peak_voltage_v", summary.peak_voltage_v)?;
        d.set_item("summary", s)?;
        Ok(d)
    }
}

/// The series of an arc run borrowed from numpy arrays: (start, step, speed) in s, s, m/s.
pub(crate) fn arc_series<'a>(
    (start_s, dt_s, speed_m_s): (f64, f64, f64),
    force_n: &'a PyReadonlyArray1<'_, f64>,
    current_a: &'a PyReadonlyArray1<'_, f64>,
    gap_m: &'a Option<PyReadonlyArray1<'_, f64>>,
    position_m: &'a Option<PyReadonlyArray1<'_, f64>>,
) -> PyPcResult<ArcSeries<'a>> {
    Ok(ArcSeries {
        start_s,
        dt_s,
        speed_m_s,
        force_n: force_n.as_slice()?,
        current_a: current_a.as_slice()?,
        gap_m: gap_m.as_ref().map(|g| g.as_slice()).transpose()?,
        position_m: position_m.as_ref().map(|x| x.as_slice()).transpose()?,
    })
}

/// The core's default arc parameters (the static voltage model), by keyword.
#[pyfunction]
fn arc_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let p = ArcParameters::default();
    let c = p.characteristic;
    let d = PyDict::new(py);
    d.set_item("contact_width_m", p.contact_width_m)?;
    d.set_item("renewal_length_m", p.renewal_length_m)?;
    d.set_item("step_s", p.step_s)?;
    d.set_item("frequency_hz", p.frequency_hz)?;
    d.set_item("phase_rad", p.phase_rad)?;
    d.set_item("power_factor_angle_rad", p.power_factor_angle_rad)?;
    d.set_item("supply_amplitude_v", p.supply_amplitude_v)?;
    d.set_item("reignition_window_s", p.reignition_window_s)?;
    d.set_item("breakdown_v", p.breakdown_v)?;
    d.set_item("breakdown_field_v_m", p.breakdown_field_v_m)?;
    d.set_item("micro_gap_m", p.micro_gap_m)?;
    d.set_item("min_current_a", p.min_current_a)?;
    d.set_item("falls_v", c.falls_v)?;
    d.set_item("gradient_v_m", c.gradient_v_m)?;
    d.set_item("power_w", c.power_w)?;
    d.set_item("power_w_m", c.power_w_m)?;
    d.set_item("cassie_tau_s", py.None())?;
    d.set_item("mayr_tau_s", py.None())?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(arc_defaults, m)?)?;
    m.add_class::<PyArcModel>()
}
