//! The records of a run ([`RunOutput`]), one sample per time step, and their empty start for a
//! [`Model`].

use super::model::Model;

/// Recorded results of a run, one sample per time step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunOutput {
    /// Time, s.
    pub time_s: Vec<f64>,
    /// Per pantograph: along-track position, m.
    pub position_m: Vec<Vec<f64>>,
    /// Per pantograph: contact force summed over the contact wires, N.
    pub contact_force_n: Vec<Vec<f64>>,
    /// Per pantograph and contact wire: contact force, N (0 while out of reach or contact).
    pub wire_force_n: Vec<Vec<Vec<f64>>>,
    /// Per pantograph and contact wire: head-to-wire gap, m (+inf while the wire is out of the
    /// head's reach, [`Model::wires_in_reach`]).
    pub wire_gap_m: Vec<Vec<Vec<f64>>>,
    /// Per pantograph: head displacement from its initial height, m.
    pub head_displacement_m: Vec<Vec<f64>>,
    /// Per pantograph: head-to-wire gap, m: positive while the contact is lost, negative while
    /// the penalty contact is pressed (the force is the penalty stiffness times −gap); with
    /// several wires in reach, the smallest of their gaps.
    pub gap_m: Vec<Vec<f64>>,
    /// Per pantograph: displacement of the lowest mass from its initial height, m.
    pub frame_displacement_m: Vec<Vec<f64>>,
    /// Along-track position of each intermediate steady arm, m.
    pub support_x_m: Vec<f64>,
    /// Per support: vertical displacement of the contact wire there, m.
    pub support_uplift_m: Vec<Vec<f64>>,
    /// Number of slack droppers at each step.
    pub slack_droppers: Vec<u32>,
    /// Smallest and largest force of every dropper over the run, N.
    pub dropper_force_range_n: Vec<[f64; 2]>,
    /// Modified-Newton iterations of each step.
    pub iterations: Vec<u32>,
    /// Per pantograph: lateral position of the contact point (stagger plus blow-off), m.
    pub contact_lateral_m: Vec<Vec<f64>>,
    /// Along-track position of each monitored contact-wire node ([`super::Model::monitor_nodes`];
    /// a windowed run: the support or mid-span the windows' nodes are nearest to; none in calm
    /// air), m.
    pub monitor_x_m: Vec<f64>,
    /// Per monitored node: lateral displacement from the calm static state, m (a windowed run:
    /// NaN at the steps whose recording window does not model the node).
    pub monitor_lateral_m: Vec<Vec<f64>>,
    /// Per monitored node: vertical displacement from the calm static state, m (NaN as above).
    pub monitor_vertical_m: Vec<Vec<f64>>,
    /// Steps of a one-pass run iterated to convergence instead, because more than
    /// [`super::stability::LagBound::max_iterated`] cable bars had rotated beyond the one-pass stability bound
    /// (`simulation.stepping`).
    pub converged_steps: usize,
    /// Steps of a one-pass run whose few cable bars beyond the stability bound were iterated
    /// within the step (the others lagged as usual).
    pub iterated_bar_steps: usize,
}

impl Model {
    /// Record the contact of pantograph `p` for state `u` at `t_s` with the per-wire `forces`
    /// of [`Model::contact`]: each wire's force and gap, their sum and the smallest gap.
    pub(super) fn record_contact(
        &self,
        u: &[f64],
        t_s: f64,
        p: usize,
        forces: &[f64],
        out: &mut RunOutput,
    ) {
        let mut gap = [f64::INFINITY].repeat(self.contact_wires());
        for wire in self.wires_in_reach(u, p, t_s) {
            gap[wire] = -self.penetration_m(p, wire, u, t_s).0;
        }
        let mut total = 0.0;
        for (wire, g) in gap.iter().enumerate() {
            let f = forces[self.contact_slot(p, wire)];
            total += f;
            out.wire_force_n[p][wire].push(f);
            out.wire_gap_m[p][wire].push(*g);
        }
        out.contact_force_n[p].push(total);
        out.gap_m[p].push(gap.iter().copied().fold(f64::INFINITY, f64::min));
    }
}

impl RunOutput {
    /// Empty records for the pantographs, supports, droppers and monitored nodes of `model`.
    pub(super) fn for_model(model: &Model) -> RunOutput {
        let c = &model.catenary;
        RunOutput {
            support_x_m: c.supports.iter().map(|s| s.x_m).collect(),
            support_uplift_m: vec![Vec::new(); c.supports.len()],
            position_m: vec![Vec::new(); model.pantographs.len()],
            contact_force_n: vec![Vec::new(); model.pantographs.len()],
            wire_force_n: vec![vec![Vec::new(); model.contact_wires()]; model.pantographs.len()],
            wire_gap_m: vec![vec![Vec::new(); model.contact_wires()]; model.pantographs.len()],
            head_displacement_m: vec![Vec::new(); model.pantographs.len()],
            gap_m: vec![Vec::new(); model.pantographs.len()],
            frame_displacement_m: vec![Vec::new(); model.pantographs.len()],
            dropper_force_range_n: c.droppers.iter().map(|d| [d.force_n, d.force_n]).collect(),
            contact_lateral_m: vec![Vec::new(); model.pantographs.len()],
            monitor_x_m: model
                .monitor_nodes
                .iter()
                .map(|&n| c.structure.coords[n][0])
                .collect(),
            monitor_lateral_m: vec![Vec::new(); model.monitor_nodes.len()],
            monitor_vertical_m: vec![Vec::new(); model.monitor_nodes.len()],
            ..Default::default()
        }
    }
}
