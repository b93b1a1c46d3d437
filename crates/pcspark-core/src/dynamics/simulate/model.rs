//! The immutable [`Model`] of one run: the validated input, the catenary in static equilibrium,
//! the pantographs, the constant system matrices (K_eff) and what the stepping needs of them.

use super::free_dofs::{FreeDofs, free_mask};
use super::setup::{check_speed, check_time_step, monitor_nodes, pressed_start, system_matrices};
use super::stability::LagBound;
use crate::dynamics::aero::{AeroLoad, FieldFrame};
use crate::dynamics::catenary::Catenary;
use crate::dynamics::config::{Config, Stepping};
use crate::dynamics::integrator::Newmark;
use crate::dynamics::linear::Linearised;
use crate::dynamics::pantograph::Pantograph;
use crate::dynamics::sparse::SymMatrix;
use crate::dynamics::window_cuts::LineStatics;
use crate::error::Result;
use std::sync::Arc;

/// The immutable model of one run.
#[derive(Debug)]
pub struct Model {
    /// Validated input.
    pub config: Config,
    /// Catenary in static equilibrium (shared by the models built alike, [`Self::new_like`]).
    pub catenary: Arc<Catenary>,
    /// Pantographs, leading first.
    pub pantographs: Vec<Pantograph>,
    /// Train speed, m/s.
    pub speed_m_s: f64,
    pub(super) mass_kg: Vec<f64>,
    pub(super) load_n: Vec<f64>,
    pub(super) fixed: Vec<bool>,
    /// `fixed` as the residual's row mask ([`free_mask`]).
    pub(super) free_mask: Vec<u64>,
    /// The free degrees of freedom, ascending (fixed ones stay at rest: the stepping skips them).
    pub(super) free: FreeDofs,
    /// The droppers' linearisation (the remainder of the one-pass stepping) and the linearised
    /// internal force when the cables are linear (linearised cables or the vertical-plane model).
    pub(super) linear: Arc<Linearised>,
    /// The cables are linearised ([`crate::dynamics::linear`]).
    pub(super) linear_cables: bool,
    /// One element pass per step ([`super::Run::step_one_pass`]) rather than iterating to convergence.
    pub(super) one_pass: bool,
    /// The stability bound of the one-pass stepping with exact cables.
    pub(super) lag_bound: LagBound,
    pub(super) k_eff: SymMatrix,
    pub(super) newmark: Newmark,
    /// Initial height of every head (at q = 0), m.
    pub(super) head_z0_m: Vec<f64>,
    /// Catenary displacements of the initial state: static equilibrium under the heads.
    pub(super) u_start: Vec<f64>,
    /// Wind load on the wires (`None` in calm air).
    pub aero: Option<AeroLoad>,
    /// Contact-wire nodes whose lateral and vertical displacements are recorded: the supports
    /// and mid-spans of the evaluation window.
    pub monitor_nodes: Vec<usize>,
}

/// Where a model of part of a line (a travelling window) sits in the line.
#[derive(Debug, Clone, Copy)]
pub struct LinePart<'a> {
    /// Its place in the line's wind field.
    pub frame: FieldFrame,
    /// Initial head height of each pantograph at the line's start, m (`None`: the model is
    /// the line's start).
    pub line_heads_m: Option<&'a [f64]>,
    /// The line's along-track state in the mean wind and the line's section of each of the
    /// model's sections: its wires' cut ends are held there (`None`: calm air).
    pub cut_ends: Option<(&'a LineStatics, &'a [usize])>,
}

impl Model {
    /// Validate, build the catenary, shape-find it and assemble the system at `speed_m_s`.
    pub fn new(config: &Config, speed_m_s: f64) -> Result<Model> {
        Model::build(config, speed_m_s, None, None)
    }

    /// [`Self::new`], sharing the catenary of `base` (and the droppers' linearisation about
    /// it) when `config` describes the same one, instead of building a copy: the runs of a
    /// batch then read one set of element records (the same model as [`Self::new`] gives).
    pub fn new_like(config: &Config, speed_m_s: f64, base: &Model) -> Result<Model> {
        Model::build(config, speed_m_s, Some(base), None)
    }

    /// [`Self::new`] for a part of a longer line (a travelling window): its wind is the part
    /// of the line's field that `part.frame` places it in, and with `part.line_heads_m` its
    /// pantographs keep the roof height of the line's start ([`Pantograph::keep_roof_height`]).
    pub fn in_line(config: &Config, speed_m_s: f64, part: &LinePart<'_>) -> Result<Model> {
        Model::build(config, speed_m_s, None, Some(part))
    }

    fn build(
        config: &Config,
        speed_m_s: f64,
        base: Option<&Model>,
        part: Option<&LinePart<'_>>,
    ) -> Result<Model> {
        config.validate()?;
        check_speed(config, speed_m_s)?;
        check_time_step(config)?;
        let base = base.filter(|b| same_catenary(&b.config, config));
        let catenary = match base {
            Some(b) => Arc::clone(&b.catenary),
            None => {
                let mut c =
                    Catenary::build_line(&config.sections(), config.simulation.element_length_m)?;
                if let Some((line, sections)) = part.and_then(|p| p.cut_ends) {
                    line.hold_cut_ends(&mut c, sections);
                }
                Arc::new(if config.simulation.vertical_plane {
                    c.into_vertical_plane()
                } else {
                    c
                })
            }
        };
        let n_cat = catenary.structure.dofs();
        let levels = config.pantograph.masses_kg.len();
        let uplift = config.uplift_n(speed_m_s);
        let mut pantographs: Vec<Pantograph> = config
            .train
            .pantograph_offsets_m
            .iter()
            .enumerate()
            .map(|(i, &off)| Pantograph::new(&config.pantograph, uplift, off, n_cat + i * levels))
            .collect();
        let newmark = Newmark {
            beta: config.simulation.newmark_beta,
            gamma: config.simulation.newmark_gamma,
            dt_s: config.simulation.dt_s,
        };
        let aero = match &config.wind {
            Some(w) => {
                let frame =
                    part.map_or_else(|| FieldFrame::of_line(config, speed_m_s), |p| p.frame);
                let duration_s = config.run_duration_s(speed_m_s);
                AeroLoad::for_catenary(&catenary, w, &frame, duration_s)?
            }
            None => None,
        };
        let wind_load = aero.as_ref().map(|a| a.start_load_n(n_cat));
        let mut start = pressed_start(config, &catenary, &pantographs, wind_load.as_deref())?;
        if let Some(line_heads_m) = part.and_then(|p| p.line_heads_m) {
            for (p, (z0, line_z0)) in pantographs.iter_mut().zip(start.1.iter().zip(line_heads_m)) {
                p.keep_roof_height(z0 - line_z0);
            }
            start = pressed_start(config, &catenary, &pantographs, wind_load.as_deref())?;
        }
        let (u_start, head_z0_m) = start;
        let dofs = n_cat + levels * pantographs.len();
        let s = &catenary.structure;
        let mut mass_kg = s.dof_masses_kg();
        let mut load_n = s.load_n.clone();
        let mut fixed = s.fixed.clone();
        mass_kg.resize(dofs, 0.0);
        load_n.resize(dofs, 0.0);
        fixed.resize(dofs, false);
        for p in &pantographs {
            mass_kg[p.first_dof..p.first_dof + levels].copy_from_slice(&p.masses_kg);
            p.add_load(&mut load_n);
        }
        let linear_cables = config.simulation.linearised_cables || config.simulation.vertical_plane;
        let one_pass = config.simulation.stepping == Stepping::OnePass;
        // With exact cables in wind, K_eff takes the catenary's tangent at the mean-wind
        // equilibrium (blown-off wires, partly unloaded droppers), which the iterations then
        // stay close to; the one-pass stepping's remainder and stability bound are taken about
        // the same state. Linear cables are linear about the calm static state, whose K₀ their
        // one-pass update needs in K_eff (the droppers slack in the mean wind are Woodbury terms).
        let k_state = aero
            .as_ref()
            .filter(|_| !linear_cables)
            .map(|_| u_start.as_slice());
        let k_eff = system_matrices(
            &catenary,
            &pantographs,
            &mass_kg,
            &fixed,
            config,
            newmark,
            k_state,
            aero.as_ref(),
        )?;
        let monitor_nodes = monitor_nodes(config, &catenary);
        let free = FreeDofs::new(&fixed);
        let dropper_bars: Vec<usize> = catenary.droppers.iter().map(|d| d.bar).collect();
        // The droppers are linearised about the static state for both (no tangent state).
        let linear = match base.filter(|b| b.one_pass_reference().is_none() && k_state.is_none()) {
            Some(b) => Arc::clone(&b.linear),
            None => Arc::new(Linearised::new(
                &catenary.structure,
                &dropper_bars,
                &catenary.structure.tangent_blocks(&vec![0.0; n_cat]),
                k_state,
            )),
        };
        let lag_bound = LagBound::new(&catenary.structure, config.simulation.dt_s, k_state);
        Ok(Model {
            config: config.clone(),
            catenary,
            pantographs,
            speed_m_s,
            mass_kg,
            load_n,
            free_mask: free_mask(&fixed),
            fixed,
            free,
            linear,
            linear_cables,
            one_pass,
            lag_bound,
            k_eff,
            newmark,
            head_z0_m,
            u_start,
            aero,
            monitor_nodes,
        })
    }

    /// The catenary displacements K_eff's tangent is taken at when not the static state: the
    /// mean-wind equilibrium u_start of exact cables in wind, about which their one-pass
    /// remainder and stability bound are taken.
    pub(super) fn one_pass_reference(&self) -> Option<&[f64]> {
        (self.aero.is_some() && !self.linear_cables).then_some(&self.u_start[..])
    }

    /// Whether a run of `other` solves with the same factorisation as a run of this model (so
    /// that both may be lanes of one [`super::Batch`]): the same K_eff, pattern and every value
    /// to the bit, the same fixed degrees of freedom and the same droppers' Woodbury terms (the
    /// contact's column cache depends on nothing else).
    pub fn shares_factor(&self, other: &Model) -> bool {
        self.fixed == other.fixed
            && self.linear == other.linear
            && self.k_eff.same_bits(&other.k_eff)
            && self.catenary.droppers.len() == other.catenary.droppers.len()
            && self
                .catenary
                .droppers
                .iter()
                .zip(&other.catenary.droppers)
                .all(|(a, b)| {
                    let bars = (
                        &self.catenary.structure.bars,
                        &other.catenary.structure.bars,
                    );
                    bars.0[a.bar].nodes == bars.1[b.bar].nodes
                })
    }

    /// Total number of degrees of freedom (fixed ones included).
    pub fn dofs(&self) -> usize {
        self.mass_kg.len()
    }

    /// Number of free degrees of freedom.
    pub fn free_dofs(&self) -> usize {
        self.free.count()
    }

    /// The effective stiffness K_eff that every step solves with (the solve bench uses it).
    pub fn k_eff(&self) -> &SymMatrix {
        &self.k_eff
    }

    /// Along-track position of pantograph `p` at time `t_s`, m.
    pub fn pantograph_x_m(&self, p: usize, t_s: f64) -> f64 {
        self.config.travel_m().0 - self.pantographs[p].offset_m + self.speed_m_s * t_s
    }

    /// Initial height of pantograph `p`'s head (where its displacement is measured from), m.
    pub fn head_z0_m(&self, p: usize) -> f64 {
        self.head_z0_m[p]
    }

    /// Duration of the run, s.
    pub fn duration_s(&self) -> f64 {
        self.config.run_duration_s(self.speed_m_s)
    }

    /// Lateral position of the contact wire in running under pantograph `p` at time `t_s` for
    /// state `u`, m.
    pub fn contact_lateral_m(&self, u: &[f64], p: usize, t_s: f64) -> f64 {
        let x = self.pantograph_x_m(p, t_s);
        self.catenary.lateral_m(self.catenary.running_wire(x), u, x)
    }

    /// Number of contact wires (one per tension section).
    pub fn contact_wires(&self) -> usize {
        self.catenary.contact_wires.len()
    }

    /// Slots of the per-wire contact forces: one per pantograph and contact wire.
    pub fn contact_slots(&self) -> usize {
        self.pantographs.len() * self.contact_wires()
    }

    /// Slot of the contact of pantograph `p` with `wire`.
    pub fn contact_slot(&self, p: usize, wire: usize) -> usize {
        p * self.contact_wires() + wire
    }

    /// The contact wires within the reach of head `p` at `t_s` for state `u`: the wire in
    /// running, and every other wire that spans the head's position with its lateral position
    /// within ± half the head's working width (`pantograph.working_width_m`).
    pub fn wires_in_reach<'a>(
        &'a self,
        u: &'a [f64],
        p: usize,
        t_s: f64,
    ) -> impl Iterator<Item = usize> + 'a {
        let x = self.pantograph_x_m(p, t_s);
        let c = &self.catenary;
        let running = if self.contact_wires() == 1 {
            0
        } else {
            c.running_wire(x)
        };
        let half_m = 0.5 * self.config.pantograph.working_width_m;
        (0..self.contact_wires()).filter(move |&w| {
            if w == running {
                return true;
            }
            let (a, b) = c.wire_ends_m(w);
            (a..=b).contains(&x) && c.lateral_m(w, u, x).abs() <= half_m
        })
    }
}

/// Whether `a` and `b` describe the same catenary in static equilibrium: the same catenary
/// table, element length and plane.
fn same_catenary(a: &Config, b: &Config) -> bool {
    a.catenary == b.catenary
        && a.line == b.line
        && a.simulation.element_length_m == b.simulation.element_length_m
        && a.simulation.vertical_plane == b.simulation.vertical_plane
}
