//! Bindings of `pcspark_core::dynamics`: one run and a batch of runs (chunked, GIL released,
//! progress between chunks) and the static analysis (shape-finding, profile, elasticity).

use crate::errors::PyPcResult;
use numpy::{IntoPyArray, PyReadonlyArray1};
use pcspark_core::dynamics::aero::WindSummary;
use pcspark_core::dynamics::catenary::Dropper;
use pcspark_core::dynamics::{
    Batch, Config, Model, Run, RunOutput, WindowedRun, build_models, en50318, factor_groups,
    statics,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// What the tables of a run need beside its records: a model's, or a windowed run's.
struct Summary<'a> {
    config: &'a Config,
    droppers: &'a [Dropper],
    dofs: usize,
    shape_residual_n: f64,
    duration_s: f64,
    speed_m_s: f64,
    windows: usize,
}

impl<'a> Summary<'a> {
    fn of_model(model: &'a Model) -> Summary<'a> {
        Summary {
            config: &model.config,
            droppers: &model.catenary.droppers,
            dofs: model.free_dofs(),
            shape_residual_n: model.catenary.shape_residual_n,
            duration_s: model.duration_s(),
            speed_m_s: model.speed_m_s,
            windows: 1,
        }
    }
}

fn model_info<'py>(py: Python<'py>, m: &Summary<'_>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("dofs", m.dofs)?;
    d.set_item("dt_s", m.config.simulation.dt_s)?;
    d.set_item("element_length_m", m.config.simulation.element_length_m)?;
    d.set_item("shape_residual_n", m.shape_residual_n)?;
    d.set_item("simulated_s", m.duration_s)?;
    d.set_item("speed_m_s", m.speed_m_s)?;
    d.set_item("uplift_n", m.config.uplift_n(m.speed_m_s))?;
    let (a, b) = m.config.window_m();
    d.set_item("window_m", (a, b))?;
    d.set_item("windows", m.windows)?;
    Ok(d)
}

fn droppers<'py>(
    py: Python<'py>,
    ds: &[Dropper],
    range: Option<&[[f64; 2]]>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("section", column(py, ds, |x| x.section as i64))?;
    d.set_item("span", column(py, ds, |x| x.span as i64))?;
    d.set_item("x_m", column(py, ds, |x| x.x_m))?;
    d.set_item("length_m", column(py, ds, |x| x.length_m))?;
    d.set_item(
        "unstrained_length_m",
        column(py, ds, |x| x.unstrained_length_m),
    )?;
    d.set_item("static_force_n", column(py, ds, |x| x.force_n))?;
    if let Some(r) = range {
        d.set_item("min_force_n", column(py, r, |x| x[0]))?;
        d.set_item("max_force_n", column(py, r, |x| x[1]))?;
    }
    Ok(d)
}

/// One value of every item as a numpy column.
fn column<'py, T, E: numpy::Element>(
    py: Python<'py>,
    items: &[T],
    value: impl Fn(&T) -> E,
) -> Bound<'py, numpy::PyArray1<E>> {
    items.iter().map(value).collect::<Vec<E>>().into_pyarray(py)
}

fn stats_dict<'py>(py: Python<'py>, s: &en50318::Statistics) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("mean_n", s.mean_n)?;
    d.set_item("std_n", s.std_n)?;
    d.set_item("std_0_5hz_n", s.std_0_5hz_n)?;
    d.set_item("std_5_20hz_n", s.std_5_20hz_n)?;
    d.set_item("stat_max_n", s.stat_max_n)?;
    d.set_item("stat_min_n", s.stat_min_n)?;
    d.set_item("max_n", s.max_n)?;
    d.set_item("min_n", s.min_n)?;
    d.set_item("uplift_support_max_mm", s.uplift_support_max_mm)?;
    d.set_item("contact_loss_pct", s.contact_loss_pct)?;
    Ok(d)
}

fn output_dict<'py>(
    py: Python<'py>,
    m: &Summary<'_>,
    out: RunOutput,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let stats: Vec<Bound<'py, PyDict>> = (0..m.config.train.pantograph_offsets_m.len())
        .map(|p| stats_dict(py, &en50318::statistics_of(m.config, &out, p)))
        .collect::<PyResult<_>>()?;
    d.set_item("stats", stats)?;
    d.set_item("info", model_info(py, m)?)?;
    d.set_item(
        "droppers",
        droppers(py, m.droppers, Some(&out.dropper_force_range_n))?,
    )?;
    d.set_item("time_s", out.time_s.into_pyarray(py))?;
    let vecs = |v: Vec<Vec<f64>>| {
        v.into_iter()
            .map(|x| x.into_pyarray(py))
            .collect::<Vec<_>>()
    };
    d.set_item("position_m", vecs(out.position_m))?;
    d.set_item("contact_force_n", vecs(out.contact_force_n))?;
    d.set_item("head_displacement_m", vecs(out.head_displacement_m))?;
    d.set_item("gap_m", vecs(out.gap_m))?;
    let per_wire = |v: Vec<Vec<Vec<f64>>>| v.into_iter().map(vecs).collect::<Vec<_>>();
    d.set_item("wire_force_n", per_wire(out.wire_force_n))?;
    d.set_item("wire_gap_m", per_wire(out.wire_gap_m))?;
    d.set_item("support_x_m", out.support_x_m.into_pyarray(py))?;
    d.set_item("support_uplift_m", vecs(out.support_uplift_m))?;
    d.set_item("slack_droppers", out.slack_droppers.into_pyarray(py))?;
    d.set_item("iterations", out.iterations.into_pyarray(py))?;
    d.set_item("converged_steps", out.converged_steps)?;
    d.set_item("iterated_bar_steps", out.iterated_bar_steps)?;
    if let Some(wind) = WindSummary::of_line(m.config, m.speed_m_s) {
        let w = PyDict::new(py);
        w.set_item("speed_at_wires_m_s", wind.speed_at_wires_m_s)?;
        w.set_item("working_width_m", m.config.pantograph.working_width_m)?;
        if let Some(f) = &wind.field {
            w.set_item("field_points", f.points)?;
            w.set_item("field_spacing_m", f.spacing_m)?;
            w.set_item("field_dt_s", f.dt_s)?;
            w.set_item("field_frequency_step_hz", f.frequency_step_hz)?;
        }
        w.set_item("contact_lateral_m", vecs(out.contact_lateral_m))?;
        w.set_item("monitor_x_m", out.monitor_x_m.into_pyarray(py))?;
        w.set_item("monitor_lateral_m", vecs(out.monitor_lateral_m))?;
        w.set_item("monitor_vertical_m", vecs(out.monitor_vertical_m))?;
        d.set_item("wind", w)?;
    }
    Ok(d)
}

/// One run of `config_toml` at `speed_kmh`; `progress(simulated_s, total_s)` is called between
/// chunks of `chunk_s` simulated seconds (with the GIL), Ctrl-C is honoured there.
#[pyfunction]
#[pyo3(signature = (config_toml, speed_kmh, progress=None, chunk_s=0.25))]
fn dynamics_simulate<'py>(
    py: Python<'py>,
    config_toml: &str,
    speed_kmh: f64,
    progress: Option<Bound<'py, PyAny>>,
    chunk_s: f64,
) -> PyPcResult<Bound<'py, PyDict>> {
    let config = Config::from_toml(config_toml)?;
    if config.simulation.travelling_window.is_some() {
        return windowed(py, &config, speed_kmh, progress);
    }
    let model = py.detach(|| Model::new(&config, speed_kmh / 3.6))?;
    let mut run = py.detach(|| Run::new(&model))?;
    let total = model.duration_s();
    let chunk = chunk_s.max(1e-3);
    while !run.finished() {
        let target = run.time_s() + chunk;
        py.detach(|| run.advance_to(target))?;
        if let Some(cb) = &progress {
            cb.call1((run.time_s().min(total), total))?;
        }
        py.check_signals()?;
    }
    let out = run.output;
    Ok(output_dict(py, &Summary::of_model(&model), out)?)
}

/// A run window after window (`simulation.travelling_window`): progress and Ctrl-C between
/// windows.
fn windowed<'py>(
    py: Python<'py>,
    config: &Config,
    speed_kmh: f64,
    progress: Option<Bound<'py, PyAny>>,
) -> PyPcResult<Bound<'py, PyDict>> {
    let speed_m_s = speed_kmh / 3.6;
    let mut run = py.detach(|| WindowedRun::new(config, speed_m_s))?;
    let total = run.duration_s();
    while !run.finished() {
        py.detach(|| run.run_next())?;
        if let Some(cb) = &progress {
            cb.call1((run.simulated_s().min(total), total))?;
        }
        py.check_signals()?;
    }
    let line = run.finish()?;
    let summary = Summary {
        config,
        droppers: &line.droppers,
        dofs: line.largest_model_dofs,
        shape_residual_n: line.shape_residual_n,
        duration_s: total,
        speed_m_s,
        windows: line.windows,
    };
    Ok(output_dict(py, &summary, line.output)?)
}

/// Runs of every `config_tomls` entry at `speed_kmh`, batched by shared factorisation of K_eff
/// (`factor_groups`, `Batch`); one result dict per entry, in order, each the same as
/// `dynamics_simulate` of it. `progress(simulated_s, total_s)`, summed over the entries, is called
/// between chunks of `chunk_s` simulated seconds (with the GIL), Ctrl-C is honoured there. An
/// error names its entry (`overrides[k]`).
#[pyfunction]
#[pyo3(signature = (config_tomls, speed_kmh, progress=None, chunk_s=0.25))]
fn dynamics_simulate_many<'py>(
    py: Python<'py>,
    config_tomls: Vec<String>,
    speed_kmh: f64,
    progress: Option<Bound<'py, PyAny>>,
    chunk_s: f64,
) -> PyPcResult<Vec<Bound<'py, PyDict>>> {
    let within = |k: usize| move |e: pcspark_core::Error| e.within(&format!("overrides[{k}]"));
    let configs = config_tomls
        .iter()
        .enumerate()
        .map(|(k, text)| Config::from_toml(text).map_err(within(k)))
        .collect::<Result<Vec<Config>, _>>()?;
    let models = py.detach(|| build_models(&configs, speed_kmh / 3.6, within))?;
    let total: f64 = models.iter().map(Model::duration_s).sum();
    let mut done_s = 0.0;
    let chunk = chunk_s.max(1e-3);
    let mut outputs: Vec<Option<RunOutput>> = vec![None; models.len()];
    for group in py.detach(|| factor_groups(&models)) {
        let lanes: Vec<&Model> = group.iter().map(|&k| &models[k]).collect();
        let mut batch = py.detach(|| Batch::new(&lanes))?;
        let group_s: f64 = lanes.iter().map(|m| m.duration_s()).sum();
        while !batch.finished() {
            let target = batch.time_s() + chunk;
            py.detach(|| batch.advance_to(target));
            if let Some(cb) = &progress {
                let lane_s = batch.time_s().min(target);
                let simulated = lanes
                    .iter()
                    .map(|m| lane_s.min(m.duration_s()))
                    .sum::<f64>();
                cb.call1((done_s + simulated.min(group_s), total))?;
            }
            py.check_signals()?;
        }
        done_s += group_s;
        for (&k, out) in group.iter().zip(py.detach(|| batch.finish())) {
            outputs[k] = Some(out.map_err(within(k))?);
        }
    }
    models
        .iter()
        .zip(outputs)
        .map(|(m, out)| {
            let summary = Summary::of_model(m);
            Ok(output_dict(py, &summary, out.unwrap_or_default())?)
        })
        .collect()
}

/// Static analysis: shape-found profile of both wires, droppers and the elasticity at
/// `positions_m` under an upward force `force_n`.
#[pyfunction]
fn dynamics_static<'py>(
    py: Python<'py>,
    config_toml: &str,
    positions_m: PyReadonlyArray1<'py, f64>,
    force_n: f64,
) -> PyPcResult<Bound<'py, PyDict>> {
    let config = Config::from_toml(config_toml)?;
    pcspark_core::check::positive("force_n", force_n, "N")?;
    let xs = positions_m.as_slice()?.to_vec();
    pcspark_core::check::finite_series("positions_m", &xs)?;
    let speed = 0.5 * config.catenary.contact_wave_speed_m_s();
    let model = py.detach(|| Model::new(&config, speed))?;
    let e = py.detach(|| statics::elasticity_m_n(&model.catenary, &xs, force_n))?;
    let c = &model.catenary;
    let s = &c.structure;
    let d = PyDict::new(py);
    d.set_item("info", model_info(py, &Summary::of_model(&model))?)?;
    d.set_item("droppers", droppers(py, &model.catenary.droppers, None)?)?;
    d.set_item("x_m", column(py, &c.contact_wires[0], |&n| s.coords[n][0]))?;
    d.set_item(
        "contact_y_m",
        column(py, &c.contact_wires[0], |&n| s.coords[n][1]),
    )?;
    d.set_item(
        "contact_z_m",
        column(py, &c.contact_wires[0], |&n| s.coords[n][2]),
    )?;
    d.set_item(
        "messenger_z_m",
        column(py, &c.messenger_wires[0], |&n| s.coords[n][2]),
    )?;
    d.set_item("elasticity_m_n", e.into_pyarray(py))?;
    d.set_item("support_force_n", column(py, &c.supports, |x| x.force_n))?;
    Ok(d)
}

/// The EN 50318 zero-phase Butterworth low-pass of `x` (cut-off `cutoff_hz`, sampled at `sample_hz`).
#[pyfunction]
fn dynamics_low_pass<'py>(
    py: Python<'py>,
    x: PyReadonlyArray1<'py, f64>,
    cutoff_hz: f64,
    sample_hz: f64,
) -> PyPcResult<Bound<'py, numpy::PyArray1<f64>>> {
    let x = x.as_slice()?;
    pcspark_core::check::finite_series("x", x)?;
    pcspark_core::check::positive("sample_hz", sample_hz, "Hz")?;
    if !(cutoff_hz >= 1e-9 && cutoff_hz <= 0.45 * sample_hz) {
        let allowed = format!("[1e-9, 0.45 * sample_hz] = [1e-9, {}]", 0.45 * sample_hz);
        return Err(
            pcspark_core::Error::out_of_range("cutoff_hz", cutoff_hz, allowed, "Hz").into(),
        );
    }
    Ok(pcspark_core::dynamics::filter::low_pass(x, cutoff_hz, sample_hz).into_pyarray(py))
}

/// Parse and validate a TOML configuration; returns it re-serialised (defaults filled in).
#[pyfunction]
fn dynamics_check_config(config_toml: &str) -> PyPcResult<String> {
    Ok(Config::from_toml(config_toml)?.to_toml()?)
}

/// The line geometry of a validated configuration (all its tension sections): support
/// positions, heights, staggers and encumbrances, every dropper's span and position, and the
/// evaluation window.
#[pyfunction]
fn dynamics_line_geometry<'py>(
    py: Python<'py>,
    config_toml: &str,
) -> PyPcResult<Bound<'py, PyDict>> {
    let config = Config::from_toml(config_toml)?;
    let g = config.line_geometry();
    let d = PyDict::new(py);
    let column = |f: fn(&pcspark_core::dynamics::line::SupportGeometry) -> f64| -> Vec<f64> {
        g.supports.iter().map(f).collect()
    };
    d.set_item("support_x_m", column(|s| s.x_m).into_pyarray(py))?;
    d.set_item("support_height_m", column(|s| s.height_m).into_pyarray(py))?;
    d.set_item(
        "support_stagger_m",
        column(|s| s.stagger_m).into_pyarray(py),
    )?;
    d.set_item(
        "support_encumbrance_m",
        column(|s| s.encumbrance_m).into_pyarray(py),
    )?;
    let (mut span, mut x) = (Vec::new(), Vec::new());
    for (s, g_s) in g.spans.iter().enumerate() {
        for &p in &g_s.dropper_positions_m {
            span.push(s as i64);
            x.push(g.supports[s].x_m + p);
        }
    }
    d.set_item("dropper_span", span.into_pyarray(py))?;
    d.set_item("dropper_x_m", x.into_pyarray(py))?;
    d.set_item("window_m", config.window_m())?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(dynamics_line_geometry, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics_simulate, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics_simulate_many, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics_static, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics_check_config, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics_low_pass, m)?)?;
    Ok(())
}
