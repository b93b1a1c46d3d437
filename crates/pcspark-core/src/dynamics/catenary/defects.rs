//! The defects of `catenary.defects` ([`crate::dynamics::defect_config`]) applied to the
//! shape-found design: a defect is what the design does not have, so the designed line is
//! found first (every dropper with its designed length, the steady arms preloaded to hold the
//! designed heights) and then changed — a missing dropper removed with its clamps and mass, a
//! slack dropper lengthened, a hard point's mass added at the nearest contact-wire node — and
//! the changed structure brought to its new static equilibrium by Newton statics. That
//! equilibrium becomes the reference configuration of the run.

use super::Catenary;
use crate::dynamics::config::CatenaryConfig;
use crate::dynamics::defect_config::DefectKind;
use crate::dynamics::element::Bar;
use crate::dynamics::line::LineGeometry;
use crate::dynamics::statics;
use crate::error::Result;

/// Out-of-balance force at which the defective section's static equilibrium is accepted, N
/// (the round-off floor of the along-track residual is about 1e-6 N).
const EQUILIBRIUM_TOLERANCE_N: f64 = 1e-4;

impl Catenary {
    /// Apply the defects of `cat` (checked against its geometry first, so an unvalidated
    /// configuration is an error, not a panic) and move the structure to its new static
    /// equilibrium (nothing changes without defects).
    pub(super) fn apply_defects(
        &mut self,
        cat: &CatenaryConfig,
        line: &LineGeometry,
    ) -> Result<()> {
        if cat.defects.is_empty() {
            return Ok(());
        }
        cat.validate_defects()?;
        let s = &self.structure;
        let design_residual_n = s.static_residual(&vec![0.0; s.dofs()]);
        let mut design_bars: Vec<Bar> = self.droppers.iter().map(|d| s.bars[d.bar]).collect();
        let mut missing = Vec::new();
        for d in &cat.defects {
            match d.kind {
                DefectKind::MissingDropper => {
                    let (span, j) = d.dropper_at().expect("a dropper defect");
                    missing.push(line.first_dropper(span) + j);
                }
                DefectKind::SlackDropper => {
                    let (span, j) = d.dropper_at().expect("a dropper defect");
                    let bar = self.droppers[line.first_dropper(span) + j].bar;
                    self.structure.bars[bar].l0_m += d.slack_m.expect("validated");
                }
                DefectKind::HardPoint => {
                    let node = self.nearest_contact_node(d.x_m.expect("validated"));
                    self.structure.add_mass(node, d.mass_kg.expect("validated"));
                }
            }
        }
        missing.sort_unstable();
        for &k in missing.iter().rev() {
            self.remove_dropper(cat, k);
            design_bars.remove(k);
        }
        self.settle(&design_residual_n, &design_bars)
    }

    /// The contact-wire node nearest to `x_m`.
    fn nearest_contact_node(&self, x_m: f64) -> usize {
        let coords = &self.structure.coords;
        *self.contact_wires[0]
            .iter()
            .min_by(|&&a, &&b| {
                let (da, db) = ((coords[a][0] - x_m).abs(), (coords[b][0] - x_m).abs());
                da.total_cmp(&db)
            })
            .expect("a wire has nodes")
    }

    /// Remove dropper `k` (mesh order) with its clamps and its mass.
    fn remove_dropper(&mut self, cat: &CatenaryConfig, k: usize) {
        let d = self.droppers.remove(k);
        let s = &mut self.structure;
        let [cw, mw] = s.bars[d.bar].nodes;
        let half_kg = 0.5 * cat.droppers.mass_kg_m * d.length_m;
        s.add_mass(cw, -(half_kg + cat.droppers.clamp_contact_kg));
        s.add_mass(mw, -(half_kg + cat.droppers.clamp_messenger_kg));
        s.bars.remove(d.bar);
        for other in &mut self.droppers {
            if other.bar > d.bar {
                other.bar -= 1;
            }
        }
    }

    /// Solve the static equilibrium of the changed structure and make it the reference
    /// configuration: nodes moved, the support springs' preload carried into the constant load
    /// (their force is k·u about the reference), droppers and supports updated by the change
    /// from their designed element (`design_bars`, one per dropper). The design's own
    /// out-of-balance force (`design_residual_n`, the shape-finding's residual) is kept, so the
    /// displacement is the defects' alone.
    fn settle(&mut self, design_residual_n: &[f64], design_bars: &[Bar]) -> Result<()> {
        let s = &mut self.structure;
        let u = statics::solve(s, design_residual_n, EQUILIBRIUM_TOLERANCE_N)?;
        let zero = vec![0.0; s.dofs()];
        for (d, design) in self.droppers.iter_mut().zip(design_bars) {
            let bar = s.bars[d.bar];
            let before = s.bar_state(design, &zero);
            let after = s.bar_state(&bar, &u);
            d.length_m += after.l_m - before.l_m;
            d.force_n = if after.slack {
                0.0
            } else {
                d.force_n + (after.force_n - before.force_n)
            };
            d.unstrained_length_m = bar.l0_m;
        }
        for node in 0..s.coords.len() {
            let d: [f64; 3] = std::array::from_fn(|axis| u[s.dof(node, axis)]);
            for (x, d) in s.coords[node].iter_mut().zip(d) {
                *x += d;
            }
        }
        for sp in &s.springs {
            s.load_n[sp.dof] -= sp.stiffness_n_m * u[sp.dof];
        }
        let arm_n_m = |dof: usize| {
            s.springs
                .iter()
                .find(|sp| sp.dof == dof)
                .map_or(0.0, |sp| sp.stiffness_n_m)
        };
        for sup in &mut self.supports {
            let dof = s.dof(sup.node, 2);
            sup.force_n -= arm_n_m(dof) * u[dof];
        }
        self.shape_residual_n = self.out_of_balance_n();
        Ok(())
    }
}
