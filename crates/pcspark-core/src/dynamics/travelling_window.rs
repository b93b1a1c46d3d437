//! Kilometres of line without one finite-element model holding all of it: a window of spans
//! that travels with the train (`[simulation.travelling_window]`).
//!
//! The line is run window after window. Window k models the spans from `run_in_spans` (plus the
//! train's length) before its *recorded* spans to `run_out_spans` after them, anchored at both
//! cut ends with the sections' tensions ([`Config::restricted`]); the train starts there
//! pressed on the wire at rest ([`super::simulate::Model`]'s pressed start), its pantographs'
//! roof at the height it has at the line's start (a pantograph whose head starts higher than at
//! the line's start presses less by its static stiffness times the difference), runs in, and the
//! records of the steps whose leading pantograph is in the recorded spans are kept. The windows'
//! recorded spans tile the line, and every window starts on the whole line's time grid, so the
//! joined records are one run's: one sample per step of `simulation.dt_s`, in order.
//!
//! What the truncation leaves out is the catenary's motion outside the window: the waves the
//! pantograph sent ahead beyond the run-out spans (reflected at the window's anchor instead) and
//! the wake of the spans before the run-in (the window starts at rest). In wind the cut ends
//! are held where the whole line's mean-wind statics put them ([`LineStatics`]), so that the
//! wires slide and carry tension in the window as in the line. The test
//! `travelling_window_follows_the_whole_line` measures it against one model of the whole line.

use super::aero::FieldFrame;
use super::catenary::Dropper;
use super::config::Config;
use super::line::{LineGeometry, SAME_SUPPORT_M};
use super::simulate::{LinePart, Model, Run, RunOutput, monitor_positions_m};
pub use super::travelling_window_config::TravellingWindowConfig;
use super::window_cuts::LineStatics;
use crate::check;
use crate::error::{Error, Result};
use crate::ordered::OrderedJobs;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

/// One window: its spans and the global steps it records.
#[derive(Debug, Clone, PartialEq)]
struct Window {
    /// First and last (exclusive) span of the window's model.
    spans: (usize, usize),
    /// Global step of the window's first local step (its start on the line's time grid).
    first_step: usize,
    /// Global steps recorded, `[from, to)`.
    records: (usize, usize),
    /// Along-track range whose droppers this window reports, m.
    droppers_m: (f64, f64),
    /// The line's index of each of the window's contact wires (its tension sections).
    wires: Vec<usize>,
}

/// What the join keeps of a window's run: its records and what it reads of the window's model.
#[derive(Debug)]
struct WindowRecords {
    out: RunOutput,
    head_z0_m: Vec<f64>,
    free_dofs: usize,
    shape_residual_n: f64,
    droppers: Vec<Dropper>,
}

/// The line's configuration, speed and windows, shared by the windows' jobs.
#[derive(Debug)]
struct Plan {
    config: Config,
    speed_m_s: f64,
    windows: Vec<Window>,
    /// The first window's model, built with the plan (its job takes it).
    first_model: Mutex<Option<Model>>,
    /// Initial head height of each pantograph at the line's start (the first window's), m: every
    /// later window's pantographs keep the roof height it gives.
    line_heads_m: Vec<f64>,
    /// The line's along-track state in the mean wind, where the windows' cut ends are held
    /// (`None`: calm air, the vertical plane or one window).
    line_statics: Option<LineStatics>,
}

/// Simulated time a window's run advances between two looks at the stop flag, s.
const STOP_CHECK_S: f64 = 0.25;

impl Plan {
    /// Build and run window `k` (`None`: stopped by `stop` between two chunks of its run); the
    /// model is dropped before the records are returned.
    fn run_window(&self, k: usize, stop: &AtomicBool) -> Option<Result<WindowRecords>> {
        let run = || -> Result<Option<WindowRecords>> {
            let first = if k == 0 {
                self.first_model.lock().map_or(None, |mut m| m.take())
            } else {
                None
            };
            let model = match first {
                Some(m) => m,
                None => self.window_model(k, Some(&self.line_heads_m))?,
            };
            let mut run = Run::new(&model)?;
            while !run.finished() {
                if stop.load(Ordering::Relaxed) {
                    return Ok(None);
                }
                run.advance_to(run.time_s() + STOP_CHECK_S)?;
            }
            Ok(Some(WindowRecords {
                out: run.output,
                head_z0_m: (0..model.pantographs.len())
                    .map(|p| model.head_z0_m(p))
                    .collect(),
                free_dofs: model.free_dofs(),
                shape_residual_n: model.catenary.shape_residual_n,
                droppers: model.catenary.droppers.clone(),
            }))
        };
        run().transpose()
    }

    /// The model of window `k`: its spans, its part of the line's wind field and, with
    /// `line_heads_m`, the roof height of the line's start.
    fn window_model(&self, k: usize, line_heads_m: Option<&[f64]>) -> Result<Model> {
        let w = &self.windows[k];
        let frame = FieldFrame {
            offset_s: w.first_step as f64 * self.config.simulation.dt_s,
            ..FieldFrame::of_line(&self.config, self.speed_m_s)
        };
        let part = LinePart {
            frame,
            line_heads_m,
            cut_ends: self.line_statics.as_ref().map(|l| (l, &w.wires[..])),
        };
        Model::in_line(&self.window_config(w)?, self.speed_m_s, &part)
    }

    /// The configuration of window `w`: its spans, its travel on the line's time grid.
    fn window_config(&self, w: &Window) -> Result<Config> {
        let (first, last) = w.spans;
        let mut c = restricted(&self.config, first, last)?;
        let (start, _) = self.config.travel_m();
        let step_m = self.speed_m_s * self.config.simulation.dt_s;
        let last_offset = c.train.pantograph_offsets_m.last().map_or(0.0, |&o| o);
        let s = &mut c.simulation;
        s.travelling_window = None;
        s.start_m = Some(start + w.first_step as f64 * step_m);
        s.end_m = Some(if w.records.1 == usize::MAX {
            self.config.travel_m().1
        } else {
            start + w.records.1 as f64 * step_m - last_offset
        });
        // The statistics of a window are not used; its evaluation window is its model's middle.
        s.evaluation_first_span = 1;
        s.evaluation_spans = (last - first).saturating_sub(2).max(1);
        Ok(c)
    }
}

/// A run of a line window after window: [`WindowedRun::run_next`] joins one window. The windows
/// are independent models, run side by side on the rayon pool ([`OrderedJobs`]: at most one
/// window's model per thread) and joined in order, so the records are the same for any thread
/// count.
#[derive(Debug)]
pub struct WindowedRun {
    plan: Arc<Plan>,
    jobs: OrderedJobs<Result<WindowRecords>>,
    next: usize,
    output: RunOutput,
    droppers: Vec<Dropper>,
    head_z0_m: Vec<f64>,
    largest_model_dofs: usize,
    shape_residual_n: f64,
}

/// What a windowed run gives: the joined records and the droppers of every window.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowedOutput {
    /// The records of the whole line, one sample per step.
    pub output: RunOutput,
    /// Every dropper of the line with its force range in `output.dropper_force_range_n`.
    pub droppers: Vec<Dropper>,
    /// Number of windows.
    pub windows: usize,
    /// Free degrees of freedom of the largest window's model.
    pub largest_model_dofs: usize,
    /// Largest out-of-balance force of a window's shape-found state, N.
    pub shape_residual_n: f64,
}

impl WindowedRun {
    /// Plan the windows of `config` (which has `simulation.travelling_window`) at `speed_m_s`,
    /// to run on the current rayon pool.
    pub fn new(config: &Config, speed_m_s: f64) -> Result<WindowedRun> {
        config.validate()?;
        let w = config
            .simulation
            .travelling_window
            .ok_or_else(|| Error::Config {
                path: "simulation.travelling_window".into(),
                message: "missing: a windowed run needs the table".into(),
            })?;
        w.validate()?;
        check::positive("speed_m_s", speed_m_s, "m/s")?;
        let windows = plan(config, &w, speed_m_s)?;
        let pantographs = config.train.pantograph_offsets_m.len();
        let supports = config.line_geometry().supports;
        let monitors = monitor_positions_m(config);
        let output = RunOutput {
            support_x_m: supports[1..supports.len() - 1]
                .iter()
                .map(|s| s.x_m)
                .collect(),
            support_uplift_m: vec![Vec::new(); supports.len() - 2],
            position_m: vec![Vec::new(); pantographs],
            contact_force_n: vec![Vec::new(); pantographs],
            wire_force_n: vec![vec![Vec::new(); config.sections().len()]; pantographs],
            wire_gap_m: vec![vec![Vec::new(); config.sections().len()]; pantographs],
            head_displacement_m: vec![Vec::new(); pantographs],
            gap_m: vec![Vec::new(); pantographs],
            frame_displacement_m: vec![Vec::new(); pantographs],
            contact_lateral_m: vec![Vec::new(); pantographs],
            monitor_lateral_m: vec![Vec::new(); monitors.len()],
            monitor_vertical_m: vec![Vec::new(); monitors.len()],
            monitor_x_m: monitors,
            ..Default::default()
        };
        let mut plan = Plan {
            config: config.clone(),
            speed_m_s,
            windows,
            first_model: Mutex::new(None),
            line_heads_m: Vec::new(),
            line_statics: None,
        };
        if plan.windows.len() > 1 {
            plan.line_statics = LineStatics::solve(config, speed_m_s)?;
        }
        let first = plan.window_model(0, None)?;
        plan.line_heads_m = (0..pantographs).map(|p| first.head_z0_m(p)).collect();
        plan.first_model = Mutex::new(Some(first));
        let plan = Arc::new(plan);
        let shared = Arc::clone(&plan);
        let jobs = OrderedJobs::new(
            plan.windows.len(),
            Arc::new(move |k, stop: &AtomicBool| shared.run_window(k, stop)),
        );
        Ok(WindowedRun {
            plan,
            jobs,
            next: 0,
            output,
            droppers: Vec::new(),
            head_z0_m: Vec::new(),
            largest_model_dofs: 0,
            shape_residual_n: 0.0,
        })
    }

    /// Number of windows.
    pub fn windows(&self) -> usize {
        self.plan.windows.len()
    }

    /// `true` once every window has been joined.
    pub fn finished(&self) -> bool {
        self.next == self.plan.windows.len()
    }

    /// Simulated time recorded so far, s.
    pub fn simulated_s(&self) -> f64 {
        self.output.time_s.last().copied().unwrap_or(0.0)
    }

    /// Duration of the whole run, s.
    pub fn duration_s(&self) -> f64 {
        self.plan.config.run_duration_s(self.plan.speed_m_s)
    }

    /// Join the next window's records (waiting for its run; the windows after it run meanwhile).
    pub fn run_next(&mut self) -> Result<()> {
        if self.finished() {
            return Ok(());
        }
        let records = self.jobs.next_result().ok_or_else(|| Error::Diverged {
            time_s: self.simulated_s(),
            reason: format!("window {} of the travelling window was stopped", self.next),
        })??;
        let w = self.plan.windows[self.next].clone();
        self.join(&w, records);
        self.next += 1;
        Ok(())
    }

    /// Run every window left and return the joined records.
    pub fn finish(mut self) -> Result<WindowedOutput> {
        while !self.finished() {
            self.run_next()?;
        }
        let mut droppers = std::mem::take(&mut self.droppers);
        for (i, d) in droppers.iter_mut().enumerate() {
            d.bar = i; // the index of the dropper's record, the bars being the windows' own
        }
        Ok(WindowedOutput {
            output: std::mem::take(&mut self.output),
            droppers,
            windows: self.plan.windows.len(),
            largest_model_dofs: self.largest_model_dofs,
            shape_residual_n: self.shape_residual_n,
        })
    }

    /// Append the steps window `w` records, its supports' uplift (the others at rest) and its
    /// droppers.
    fn join(&mut self, w: &Window, r: WindowRecords) {
        if self.head_z0_m.is_empty() {
            self.head_z0_m.clone_from(&r.head_z0_m);
        }
        self.largest_model_dofs = self.largest_model_dofs.max(r.free_dofs);
        self.shape_residual_n = self.shape_residual_n.max(r.shape_residual_n);
        let out = r.out;
        let steps = out.time_s.len();
        let to = if w.records.1 == usize::MAX {
            steps
        } else {
            (w.records.1 - w.first_step).min(steps)
        };
        let from = (w.records.0 - w.first_step).min(to);
        let offset_s = w.first_step as f64 * self.plan.config.simulation.dt_s;
        let o = &mut self.output;
        o.time_s
            .extend(out.time_s[from..to].iter().map(|t| t + offset_s));
        o.iterations.extend_from_slice(&out.iterations[from..to]);
        o.slack_droppers
            .extend_from_slice(&out.slack_droppers[from..to]);
        for (p, z0) in r.head_z0_m.iter().enumerate() {
            let dz = z0 - self.head_z0_m[p];
            o.position_m[p].extend_from_slice(&out.position_m[p][from..to]);
            o.contact_force_n[p].extend_from_slice(&out.contact_force_n[p][from..to]);
            o.head_displacement_m[p]
                .extend(out.head_displacement_m[p][from..to].iter().map(|u| u + dz));
            o.gap_m[p].extend_from_slice(&out.gap_m[p][from..to]);
            o.frame_displacement_m[p]
                .extend(out.frame_displacement_m[p][from..to].iter().map(|u| u + dz));
            o.contact_lateral_m[p].extend_from_slice(&out.contact_lateral_m[p][from..to]);
            for (wire, (force, gap)) in o.wire_force_n[p]
                .iter_mut()
                .zip(&mut o.wire_gap_m[p])
                .enumerate()
            {
                match w.wires.iter().position(|&k| k == wire) {
                    Some(j) => {
                        force.extend_from_slice(&out.wire_force_n[p][j][from..to]);
                        gap.extend_from_slice(&out.wire_gap_m[p][j][from..to]);
                    }
                    None => {
                        force.resize(force.len() + (to - from), 0.0);
                        gap.resize(gap.len() + (to - from), f64::INFINITY);
                    }
                }
            }
        }
        for (k, x) in o.support_x_m.iter().enumerate() {
            let local = out.support_x_m.iter().position(|&y| (y - x).abs() < 1e-9);
            let uplift = &mut o.support_uplift_m[k];
            match local {
                Some(j) => uplift.extend_from_slice(&out.support_uplift_m[j][from..to]),
                None => uplift.resize(uplift.len() + (to - from), 0.0),
            }
        }
        let half_element_m = 0.5 * self.plan.config.simulation.element_length_m;
        for (k, x) in o.monitor_x_m.iter().enumerate() {
            let local = out
                .monitor_x_m
                .iter()
                .position(|&y| (y - x).abs() <= half_element_m);
            let (lateral, vertical) = (&mut o.monitor_lateral_m[k], &mut o.monitor_vertical_m[k]);
            match local {
                Some(j) => {
                    lateral.extend_from_slice(&out.monitor_lateral_m[j][from..to]);
                    vertical.extend_from_slice(&out.monitor_vertical_m[j][from..to]);
                }
                None => {
                    lateral.resize(lateral.len() + (to - from), f64::NAN);
                    vertical.resize(vertical.len() + (to - from), f64::NAN);
                }
            }
        }
        let (a, b) = w.droppers_m;
        let first_span = w.spans.0;
        for (d, range) in r.droppers.iter().zip(&out.dropper_force_range_n) {
            if (a..b).contains(&d.x_m) {
                self.droppers.push(Dropper {
                    span: d.span + first_span,
                    ..*d
                });
                o.dropper_force_range_n.push(*range);
            }
        }
        o.converged_steps += out.converged_steps;
        o.iterated_bar_steps += out.iterated_bar_steps;
    }
}

/// The line restricted to spans `first..last`, or the line itself when that is all of it (so
/// that a line within one window is run exactly as one model).
fn restricted(config: &Config, first: usize, last: usize) -> Result<Config> {
    if first == 0 && last == config.line_geometry().span_count() {
        return Ok(config.clone());
    }
    config.restricted(first, last)
}

/// The windows of a line: recorded spans of `w.spans` tiling the travel, each modelled with its
/// run-in (plus the train's length) before and its run-out after.
fn plan(config: &Config, w: &TravellingWindowConfig, speed_m_s: f64) -> Result<Vec<Window>> {
    let g = config.line_geometry();
    let n = g.span_count();
    let overlaps = overlaps_m(config);
    let (start, end) = config.travel_m();
    let last_offset = config.train.pantograph_offsets_m.last().map_or(0.0, |&o| o);
    let lead_end_m = end + last_offset;
    let step_m = speed_m_s * config.simulation.dt_s;
    let x = |s: usize| g.supports[s.min(n)].x_m;
    // The span the leading pantograph starts in, and the supports that end each recorded part.
    let first_span = g
        .supports
        .partition_point(|s| s.x_m <= start)
        .saturating_sub(1);
    let mut windows = Vec::new();
    let mut rec_first = first_span;
    let mut rec_step = 0usize;
    loop {
        let rec_last = rec_first + w.spans;
        // The last window: the line's end is within its run-out, or the travel ends in its
        // recorded spans.
        let last_window = rec_last + w.run_out_spans >= n || x(rec_last) >= lead_end_m;
        let end_step = if last_window {
            usize::MAX
        } else {
            ((x(rec_last) - start) / step_m).ceil() as usize
        };
        // Where the leading pantograph starts: run_in_spans before the recorded part (not before
        // the line's own start), on the line's time grid.
        let run_in_x = x(rec_first.saturating_sub(w.run_in_spans));
        let first_step = if windows.is_empty() {
            0
        } else {
            (((run_in_x - start) / step_m).floor().max(0.0) as usize).min(rec_step)
        };
        let train_start = start + first_step as f64 * step_m - last_offset;
        // The model starts one span before the trailing pantograph's start span (its anchor span).
        let model_first = if windows.is_empty() {
            0
        } else {
            g.supports
                .partition_point(|s| s.x_m <= train_start)
                .saturating_sub(2)
        };
        let model_last = if last_window {
            n
        } else {
            (rec_last + w.run_out_spans).min(n)
        };
        let droppers_m = (
            if windows.is_empty() {
                f64::NEG_INFINITY
            } else {
                x(rec_first)
            },
            if last_window {
                f64::INFINITY
            } else {
                x(rec_last)
            },
        );
        let spans = outside_overlaps(&overlaps, &g, model_first, model_last);
        let wires = config
            .sections_within(spans.0, spans.1)?
            .iter()
            .map(|&(k, _, _)| k)
            .collect();
        windows.push(Window {
            spans,
            wires,
            first_step,
            records: (rec_step, end_step),
            droppers_m,
        });
        if last_window {
            return Ok(windows);
        }
        rec_first = rec_last;
        rec_step = end_step;
    }
}

/// The overlaps of a line: from the start of each section after the first to the end of the
/// section before, m.
fn overlaps_m(config: &Config) -> Vec<(f64, f64)> {
    let sections = config.sections();
    sections
        .windows(2)
        .map(|pair| (pair[1].geometry().start_m(), pair[0].geometry().end_m()))
        .collect()
}

/// Model spans `first..last` moved out of the overlaps, so that a window is cut where one wire
/// runs: a start inside an overlap moves back to the overlap's start, an end inside one forward
/// to the support after its end (within the line).
fn outside_overlaps(
    overlaps: &[(f64, f64)],
    g: &LineGeometry,
    first: usize,
    last: usize,
) -> (usize, usize) {
    let n = g.span_count();
    let support = |x: f64| {
        g.supports
            .partition_point(|s| s.x_m < x - SAME_SUPPORT_M)
            .min(n)
    };
    let (mut first, mut last) = (first, last);
    for &(a, b) in overlaps {
        let x = g.supports[first].x_m;
        if x > a + SAME_SUPPORT_M && x < b - SAME_SUPPORT_M {
            first = support(a);
        }
        let x = g.supports[last].x_m;
        if x > a + SAME_SUPPORT_M && x < b + SAME_SUPPORT_M {
            last = (support(b) + 1).min(n);
        }
    }
    (first, last)
}
