//! A [`Run`] in progress: the state, the one factorisation of K_eff, the scratch and the records;
//! it steps a [`Model`] from its pressed initial state to the end of the run.

use super::factor::{Factor, now};
use super::model::Model;
use super::output::RunOutput;
use super::residual::Pass;
use crate::dynamics::contact::ActiveContact;
use crate::dynamics::integrator::{State, check_finite};
use crate::dynamics::linear::Remainder;
use crate::error::{Error, Result};
use std::borrow::Borrow;

/// A run in progress: the model, the state, the scratch and the records. Its solves go
/// through `F`: its own [`Factor`], or one that the lanes of a [`super::Batch`] share.
pub struct Run<'m, F: Borrow<Factor> = Factor> {
    pub(super) model: &'m Model,
    pub(super) factor: F,
    /// The run's lane in its batch's solves (0 for a single run).
    pub(super) lane: usize,
    pub(super) state: State,
    pub(super) previous: State,
    pub(super) residual: Vec<f64>,
    pub(super) forces: Vec<f64>,
    pub(super) active: Vec<ActiveContact>,
    /// Droppers' nonlinear forces of the linearised model (empty for exact cables).
    pub(super) remainder: Remainder,
    /// max ρ of the one-pass stability bound at the last element pass.
    pub(super) rotation: f64,
    /// The records so far.
    pub output: RunOutput,
}

impl<'m> Run<'m> {
    /// Factorise K_eff once and set the initial state: catenary at rest in static equilibrium,
    /// heads pressed on the wire with the uplift force.
    pub fn new(model: &'m Model) -> Result<Run<'m>> {
        let factor = Factor::new(&model.k_eff, model.pantographs.len())?;
        Ok(Run::with_factor(model, factor, 0))
    }

    /// One Newmark step with modified-Newton iterations.
    pub fn step(&mut self) -> Result<()> {
        now(self.step_async())
    }

    /// Step until `t_end_s` or the end of the run.
    pub fn advance_to(&mut self, t_end_s: f64) -> Result<()> {
        while !self.finished() && self.state.time_s < t_end_s - 0.5 * self.model.newmark.dt_s {
            self.step()?;
        }
        Ok(())
    }

    /// Run to the end and return the records.
    pub fn finish(mut self) -> Result<RunOutput> {
        self.advance_to(f64::INFINITY)?;
        Ok(self.output)
    }
}

impl<'m, F: Borrow<Factor>> Run<'m, F> {
    /// The initial state of `model` (catenary at rest in static equilibrium, heads pressed on
    /// the wire with the uplift force), solving through `factor` (of the model's K_eff) as
    /// lane `lane`.
    pub(super) fn with_factor(model: &'m Model, factor: F, lane: usize) -> Run<'m, F> {
        let n = model.dofs();
        let mut state = State::at_rest(n);
        state.u[..model.u_start.len()].copy_from_slice(&model.u_start);
        let mut residual = vec![0.0; n];
        let mut forces = vec![0.0; model.contact_slots()];
        let mut active = Vec::new();
        let mut remainder = Remainder::new(&model.linear, model.lag_bound.limit);
        let pass = model.residual(
            &state,
            0.0,
            &mut forces,
            &mut residual,
            &mut active,
            &mut remainder,
        );
        for (i, ai) in state.a.iter_mut().enumerate() {
            if !model.fixed[i] && model.mass_kg[i] > 0.0 {
                *ai = -residual[i] / model.mass_kg[i];
            }
        }
        let output = RunOutput::for_model(model);
        let mut run = Run {
            model,
            factor,
            lane,
            previous: state.clone(),
            state,
            residual,
            forces,
            active,
            remainder,
            rotation: pass.rotation,
            output,
        };
        run.record(0);
        run
    }

    /// The current state: displacement, velocity and acceleration of every DOF (numbered by
    /// [`crate::dynamics::structure::Structure::dof`], then the pantographs').
    pub fn state(&self) -> &State {
        &self.state
    }

    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.state.time_s
    }

    /// `true` once the trailing pantograph has reached the end of the run.
    pub fn finished(&self) -> bool {
        self.state.time_s >= self.model.duration_s() - 0.5 * self.model.newmark.dt_s
    }

    /// One Newmark step with modified-Newton iterations, its solves through the factor.
    pub(super) async fn step_async(&mut self) -> Result<()> {
        let m = self.model;
        if m.one_pass && (self.rotation < m.lag_bound.limit || self.few_beyond()) {
            self.step_one_pass().await
        } else {
            if m.one_pass {
                self.output.converged_steps += 1;
            }
            self.step_full().await
        }
    }

    /// Save the state as the previous one and advance the time; returns the new time, s.
    pub(super) fn begin_step(&mut self) -> f64 {
        std::mem::swap(&mut self.previous, &mut self.state);
        self.state.time_s = self.previous.time_s + self.model.newmark.dt_s;
        self.state.time_s
    }

    /// The whole residual of the current state at `t_s` into the scratch (forces, contacts and
    /// the droppers' remainder with it); keeps the pass's max ρ for the next step's choice.
    pub(super) fn full_residual(&mut self, t_s: f64) -> Pass {
        let pass = self.model.residual(
            &self.state,
            t_s,
            &mut self.forces,
            &mut self.residual,
            &mut self.active,
            &mut self.remainder,
        );
        self.rotation = pass.rotation;
        pass
    }

    /// `true` when `worst_n` is within the tolerance; an error when it is not finite.
    pub(super) fn converged(&self, t_s: f64, worst_n: f64) -> Result<bool> {
        check_finite(t_s, worst_n)?;
        Ok(worst_n <= self.model.config.simulation.tolerance_n)
    }

    /// The residual in place becomes the Newton correction: the solve with K_eff and the
    /// Woodbury terms of the active contacts and the slack droppers.
    pub(super) async fn newton_correction(&mut self) {
        let factor = self.factor.borrow();
        let r = std::mem::take(&mut self.residual);
        self.residual = factor.solve(self.lane, r).await;
        factor.correct(
            &mut self.residual,
            &self.active,
            self.model.config.contact.stiffness_n_m,
            &self.remainder.terms,
        );
    }

    /// Accept the step: record it with its number of residual checks.
    pub(super) fn accept(&mut self, slack: usize, iterations: usize) {
        self.output.slack_droppers.push(slack as u32);
        self.record(iterations as u32);
    }

    /// Record the converged state of a step taken with `iterations` residual checks.
    fn record(&mut self, iterations: u32) {
        let m = self.model;
        let t = self.state.time_s;
        let out = &mut self.output;
        out.time_s.push(t);
        out.iterations.push(iterations);
        if out.slack_droppers.len() < out.time_s.len() {
            out.slack_droppers.push(0);
        }
        m.contact(&self.state.u, t, &mut self.forces, None, &mut self.active);
        for (p, panto) in m.pantographs.iter().enumerate() {
            out.position_m[p].push(m.pantograph_x_m(p, t));
            m.record_contact(&self.state.u, t, p, &self.forces, out);
            out.head_displacement_m[p].push(self.state.u[panto.head_dof()]);
            out.frame_displacement_m[p].push(self.state.u[panto.first_dof + panto.levels() - 1]);
            out.contact_lateral_m[p].push(m.contact_lateral_m(&self.state.u, p, t));
        }
        let s = &m.catenary.structure;
        let u = &self.state.u;
        for (k, &n) in m.monitor_nodes.iter().enumerate() {
            out.monitor_lateral_m[k].push(u[s.dof(n, 1)]);
            out.monitor_vertical_m[k].push(u[s.dof(n, 2)]);
        }
        for (k, sup) in m.catenary.supports.iter().enumerate() {
            out.support_uplift_m[k].push(u[s.dof(sup.node, 2)]);
        }
        for (k, d) in m.catenary.droppers.iter().enumerate() {
            let bar = &s.bars[d.bar];
            let f = s.bar_state(bar, &self.state.u).force_n;
            let r = &mut out.dropper_force_range_n[k];
            r[0] = r[0].min(f);
            r[1] = r[1].max(f);
        }
    }
}

pub(super) fn not_converged(time_s: f64, m: &Model) -> Error {
    Error::Diverged {
        time_s,
        reason: format!(
            "modified Newton did not converge in {} iterations (tolerance {} N)",
            m.config.simulation.max_iterations, m.config.simulation.tolerance_n
        ),
    }
}
