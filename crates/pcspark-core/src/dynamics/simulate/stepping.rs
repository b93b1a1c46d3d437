//! The two ways a [`Run`] takes a Newmark step: modified Newton on the full residual until it
//! converges ([`Run::step_full`]), or one element pass and updates on the droppers' and the
//! contact's remainder ([`Run::step_one_pass`]), within the one-pass stability bound.

use super::factor::Factor;
use super::run::{Run, not_converged};
use crate::error::Result;
use std::borrow::Borrow;

impl<F: Borrow<Factor>> Run<'_, F> {
    /// Modified Newton on the full residual (exact or linearised elements), re-evaluated after
    /// every update.
    pub(super) async fn step_full(&mut self) -> Result<()> {
        let m = self.model;
        let nm = m.newmark.coefficients();
        let t = self.begin_step();
        // The converged stepping's Newton matrix: K_eff and the active contacts (the droppers'
        // Woodbury terms belong to the one-pass remainder).
        self.remainder.terms.clear();
        let (pu, pv, pa) = self.previous.slices();
        let u = &mut self.state.u[..];
        for r in m.free.runs() {
            let previous = pu[r.clone()].iter().zip(&pv[r.clone()]).zip(&pa[r.clone()]);
            for (u, ((&un, &vn), &an)) in u[r].iter_mut().zip(previous) {
                *u = nm.predict(un, vn, an);
            }
        }
        for iteration in 1..=m.config.simulation.max_iterations {
            let (pu, pv, pa) = self.previous.slices();
            let (u, v, a) = self.state.slices_mut();
            for r in m.free.runs() {
                let previous = pu[r.clone()].iter().zip(&pv[r.clone()]).zip(&pa[r.clone()]);
                let now = u[r.clone()]
                    .iter()
                    .zip(v[r.clone()].iter_mut())
                    .zip(&mut a[r]);
                for (((&u, v), a), ((&un, &vn), &an)) in now.zip(previous) {
                    (*a, *v) = nm.kinematics(u, un, vn, an);
                }
            }
            let pass = self.full_residual(t);
            if self.converged(t, pass.worst_n)? {
                self.accept(pass.slack, iteration);
                return Ok(());
            }
            self.newton_correction().await;
            let (d, u) = (&self.residual[..], &mut self.state.u[..]);
            for r in m.free.runs() {
                u[r.clone()]
                    .iter_mut()
                    .zip(&d[r])
                    .for_each(|(u, d)| *u -= d);
            }
        }
        Err(not_converged(t, m))
    }

    /// One element pass per step ([`crate::dynamics::linear`]): the full residual once at the predictor,
    /// then updates whose residual is the droppers' and the contact's remainder only. With
    /// linear cables the remainder is the whole residual; with exact cables their change over
    /// the update (second order in the wires' dynamic slopes) enters the next step's residual.
    ///
    /// The updates need only the increments, so the step starts in place: the predictor
    /// overwrites the state (half the memory traffic of writing a second copy; the previous
    /// state is kept only by [`Self::step_full`]).
    pub(super) async fn step_one_pass(&mut self) -> Result<()> {
        let m = self.model;
        let lin = &m.linear;
        let nm = m.newmark.coefficients();
        self.state.time_s += m.newmark.dt_s;
        let t = self.state.time_s;
        let (u, v, a) = self.state.slices_mut();
        for r in m.free.runs() {
            let (u, v, a) = (&mut u[r.clone()], &mut v[r.clone()], &mut a[r]);
            for ((u, v), a) in u.iter_mut().zip(v.iter_mut()).zip(a.iter_mut()) {
                let (un, vn, an) = (*u, *v, *a);
                *u = nm.predict(un, vn, an);
                (*a, *v) = nm.kinematics(*u, un, vn, an);
            }
        }
        let pass = self.full_residual(t);
        let mut slack = pass.slack;
        let mut worst = pass.worst_n;
        let s = &m.catenary.structure;
        // Cable bars beyond the stability bound (listed by the element pass) are not lagged:
        // their change over the updates is iterated, as the droppers' is.
        if !m.linear_cables && pass.rotation >= m.lag_bound.limit {
            self.output.iterated_bar_steps += 1;
        } else {
            self.remainder.beyond.bars.clear();
        }
        let reference = m.one_pass_reference();
        self.remainder.iterate_bars(s, &self.state.u, reference);
        let (ca, cv) = (m.newmark.mass_coef(), m.newmark.damping_coef());
        for iteration in 1..=m.config.simulation.max_iterations {
            if self.converged(t, worst)? {
                self.accept(slack, iteration);
                return Ok(());
            }
            self.remainder.prepare(lin, s, &m.fixed);
            self.newton_correction().await;
            self.remainder.record_update(&self.residual);
            // The update leaves the residual zero for the remainder: taken from the free rows,
            // and zero at the fixed ones (zero right-hand side, decoupled in K_eff).
            let d = &mut self.residual[..];
            let (u, v, a) = self.state.slices_mut();
            for r in m.free.runs() {
                let (d, u) = (&mut d[r.clone()], &mut u[r.clone()]);
                let (v, a) = (&mut v[r.clone()], &mut a[r]);
                let rows = d
                    .iter_mut()
                    .zip(u.iter_mut())
                    .zip(v.iter_mut().zip(a.iter_mut()));
                for ((d, u), (v, a)) in rows {
                    let di = std::mem::take(d);
                    *u -= di;
                    *a -= ca * di;
                    *v -= cv * di;
                }
            }
            let st = &self.state;
            slack = self.remainder.update(lin, s, &st.u, &mut self.residual);
            m.contact_remainder(
                &st.u,
                t,
                &mut self.forces,
                &mut self.active,
                &mut self.residual,
            );
            worst = self.remainder.worst(lin, s, &m.fixed, &mut self.residual);
            worst = worst.max(m.contact_worst(&st.u, t, &mut self.residual));
        }
        Err(not_converged(t, m))
    }

    /// Whether at most [`super::stability::LagBound::max_iterated`] cable bars are beyond the one-pass stability
    /// bound in the current state (without counting them when there is no such limit).
    pub(super) fn few_beyond(&mut self) -> bool {
        let m = self.model;
        if m.lag_bound.max_iterated == usize::MAX {
            return true;
        }
        let s = &m.catenary.structure;
        let beyond = &mut self.remainder.beyond;
        s.bars_beyond(&m.lag_bound.bars, &self.state.u, beyond);
        beyond.bars.len() <= m.lag_bound.max_iterated
    }
}

#[cfg(test)]
mod tests {
    use super::super::Model;
    use super::*;
    use crate::dynamics::config::{Config, Stepping};

    /// 5 spans of the 2018 catenary, evaluated over the third.
    fn five_span_2018() -> Config {
        let text = include_str!("../../../../../python/pcspark/data/en50318_2018.toml");
        let mut c = Config::from_toml(text).unwrap();
        c.catenary.spans = Some(5);
        c.simulation.evaluation_first_span = 2;
        c.simulation.evaluation_spans = 1;
        c
    }

    /// Run `steps` steps of `c` at 320 km/h and give `check` the step index, the time, the
    /// run and a fresh evaluation of the whole residual at every accepted state.
    fn with_fresh_residuals(
        c: &Config,
        steps: usize,
        mut check: impl FnMut(usize, f64, &Run, &[f64]),
    ) {
        let model = Model::new(c, 320.0 / 3.6).unwrap();
        let mut run = Run::new(&model).unwrap();
        let mut r = vec![0.0; model.dofs()];
        let (mut forces, mut active) = (vec![0.0; model.contact_slots()], Vec::new());
        let mut remainder = run.remainder.clone();
        for k in 0..steps {
            run.step().unwrap();
            let t = run.time_s();
            model.residual(
                &run.state,
                t,
                &mut forces,
                &mut r,
                &mut active,
                &mut remainder,
            );
            check(k, t, &run, &r);
        }
    }

    /// The linearised stepping accepts a step on the remainder of the droppers and the contact
    /// only; a fresh evaluation of the whole residual at every accepted state must agree, i.e.
    /// be within the tolerance too (coarse 5-span 2018 model, 0.6 s, droppers slackening).
    #[test]
    fn linearised_steps_leave_a_full_residual_within_the_tolerance() {
        let mut c = five_span_2018();
        c.simulation.element_length_m = 1.0;
        c.simulation.dt_s = 2e-3;
        c.simulation.linearised_cables = true;
        let (mut solves, mut slack) = (0, 0);
        with_fresh_residuals(&c, 300, |_, t, run, r| {
            solves += run.output.iterations.last().unwrap() - 1;
            slack += run.output.slack_droppers.last().unwrap();
            let worst = r.iter().fold(0.0f64, |w, x| w.max(x.abs()));
            assert!(
                worst <= 1.001 * c.simulation.tolerance_n,
                "t = {t}: residual {worst} N"
            );
        });
        assert!(solves >= 300 && slack > 0, "{solves} solves, {slack} slack");
    }

    /// The one-pass stepping of the exact cables leaves the change of the cable forces over a
    /// step's update, (K_t − K₀)·Δ, to the next step: a fresh evaluation of the whole residual at
    /// every accepted state shows that defect. It must stay small (across the wires ~1 N, about
    /// 0.3 µm against the inertial stiffness M/(β·Δt²); along track tens of N, i.e. nm of stretch)
    /// and must not grow over the run (5-span 2018 model, 320 km/h, the validation's numerics,
    /// 0.6 s; observed: ≤ 1.2 N across, ≤ 36 N along track, 123 of 1 200 steps iterated).
    #[test]
    fn one_pass_defect_of_the_exact_cables_stays_small() {
        let mut c = five_span_2018();
        c.simulation.stepping = Stepping::OnePass;
        let mut worst = vec![[0.0f64; 2]; 3];
        let mut iterated = 0;
        with_fresh_residuals(&c, 1200, |k, _, run, r| {
            let w = &mut worst[k / 400];
            let n_cat = run.model.catenary.structure.dofs();
            for (i, x) in r[..n_cat].iter().enumerate() {
                let axis = usize::from(i % 3 != 0);
                w[axis] = w[axis].max(x.abs());
            }
            iterated = run.output.converged_steps;
        });
        assert!(iterated < 300, "{iterated} of 1200 steps iterated");
        for (third, [along, across]) in worst.iter().enumerate() {
            assert!(
                *across <= 3.0 && *along <= 100.0,
                "{third}: defect {along} N along, {across} N across"
            );
        }
        assert!(
            worst[2][0] <= 2.0 * worst[0][0].max(worst[1][0]),
            "growing defect {worst:?}"
        );
    }
}
