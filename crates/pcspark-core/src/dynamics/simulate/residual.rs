//! The residual of the equations of motion (eq. 12) and the penalty contact (eq. 11): the
//! [`Model`]'s evaluation of M·a + C·v + f_int(u) − f_ext − f_contact, its contact parts for
//! the one-pass updates, and the fixed rows' zeroing with the largest free residual.

use super::model::Model;
use crate::dynamics::contact::{ActiveContact, penalty_force_n};
use crate::dynamics::integrator::State;
use crate::dynamics::irregularity;
use crate::dynamics::linear::{Damping, Inertia, Remainder};

impl Model {
    /// Contact force of every pantograph on every contact wire for state `u` at time `t_s`
    /// into `forces` (slot `p·wires + w`, 0 for a wire out of the head's reach); when `out` is
    /// given, the contact forces on head and wire nodes times `sign` are added into it, and
    /// the contacts in force are listed in `active`.
    pub(super) fn contact(
        &self,
        u: &[f64],
        t_s: f64,
        forces: &mut [f64],
        out: Option<(&mut [f64], f64)>,
        active: &mut Vec<ActiveContact>,
    ) {
        active.clear();
        forces.fill(0.0);
        let ks = self.config.contact.stiffness_n_m;
        let mut out = out;
        let s = &self.catenary.structure;
        for (p, panto) in self.pantographs.iter().enumerate() {
            for wire in self.wires_in_reach(u, p, t_s) {
                let (penetration, nodes, w) = self.penetration_m(p, wire, u, t_s);
                let force = penalty_force_n(ks, penetration);
                forces[self.contact_slot(p, wire)] = force;
                if force > 0.0 {
                    active.push(self.active_contact(panto.head_dof(), wire, nodes, w));
                }
                if let Some((r, sign)) = out.as_mut() {
                    r[panto.head_dof()] -= *sign * force;
                    for k in 0..2 {
                        r[s.dof(nodes[k], 2)] += *sign * force * w[k];
                    }
                }
            }
        }
    }

    /// The Newton term of the contact of head `head_dof` with `wire` at its element `nodes`.
    fn active_contact(
        &self,
        head_dof: usize,
        wire: usize,
        nodes: [usize; 2],
        w: [f64; 2],
    ) -> ActiveContact {
        let s = &self.catenary.structure;
        let wire_dofs = nodes.map(|n| s.dof(n, 2));
        let mut ahead = self
            .catenary
            .contact_nodes_ahead(wire, nodes[1])
            .iter()
            .map(|&n| s.dof(n, 2))
            .filter(|&d| !self.fixed[d]);
        ActiveContact {
            head_dof,
            wire,
            wire_dofs,
            ahead: std::array::from_fn(|_| ahead.next().unwrap_or(usize::MAX)),
            // A fixed wire DOF takes no part in the Newton update.
            weights: std::array::from_fn(|k| if self.fixed[wire_dofs[k]] { 0.0 } else { w[k] }),
        }
    }

    /// The contact's part of the remainder after an update to `u` (linearised stepping, see
    /// [`crate::dynamics::linear`]): g_c·(P_c(u) − [c active]·k_s·δ_c(u)) added into `r` for
    /// every contact of a head with a wire, then `forces` and `active` set for `u`.
    pub(super) fn contact_remainder(
        &self,
        u: &[f64],
        t_s: f64,
        forces: &mut [f64],
        active: &mut Vec<ActiveContact>,
        r: &mut [f64],
    ) {
        let ks = self.config.contact.stiffness_n_m;
        let s = &self.catenary.structure;
        for (p, panto) in self.pantographs.iter().enumerate() {
            for wire in self.wires_in_reach(u, p, t_s) {
                let (penetration, nodes, w) = self.penetration_m(p, wire, u, t_s);
                let was_active = active
                    .iter()
                    .any(|c| c.head_dof == panto.head_dof() && c.wire == wire);
                let linear = if was_active { ks * penetration } else { 0.0 };
                let change = penalty_force_n(ks, penetration) - linear;
                r[panto.head_dof()] += change;
                for k in 0..2 {
                    r[s.dof(nodes[k], 2)] -= change * w[k];
                }
            }
        }
        self.contact(u, t_s, forces, None, active);
    }

    /// Largest |r| at the heads' and contact points' degrees of freedom, fixed ones zeroed.
    pub(super) fn contact_worst(&self, u: &[f64], t_s: f64, r: &mut [f64]) -> f64 {
        let mut worst = 0.0f64;
        let s = &self.catenary.structure;
        for (p, panto) in self.pantographs.iter().enumerate() {
            for wire in self.wires_in_reach(u, p, t_s) {
                let (_, nodes, _) = self.penetration_m(p, wire, u, t_s);
                for dof in [panto.head_dof(), s.dof(nodes[0], 2), s.dof(nodes[1], 2)] {
                    if self.fixed[dof] {
                        r[dof] = 0.0;
                    }
                    worst = worst.max(r[dof].abs());
                }
            }
        }
        worst
    }

    /// Penetration of head `p` into the running surface of `wire` for state `u` at `t_s`, m,
    /// and the contact-wire element's two nodes and weights.
    pub(super) fn penetration_m(
        &self,
        p: usize,
        wire: usize,
        u: &[f64],
        t_s: f64,
    ) -> (f64, [usize; 2], [f64; 2]) {
        let x = self.pantograph_x_m(p, t_s);
        let (z_wire, nodes, w) = self.catenary.contact_point(wire, u, x);
        let z_head = self.head_z0_m[p] + u[self.pantographs[p].head_dof()];
        let gap = z_head - z_wire - irregularity::height_m(&self.config.irregularity, x);
        (gap, nodes, w)
    }

    /// Residual M·a + C·v + f_int(u) − f_ext − f_contact into `r` (zero at fixed DOFs); returns
    /// the number of slack droppers. With the linearised internal force, the droppers'
    /// nonlinear parts are stored in `remainder` (see [`crate::dynamics::linear`]).
    ///
    /// External forces beyond the constant load are added after the pantographs. The one-solve
    /// linearised stepping is used only without them ([`super::Run::step`]): a force that depends on
    /// u or v would have to add its change over an update to the remainder (as the droppers
    /// and the contact do).
    pub(super) fn residual(
        &self,
        st: &State,
        t_s: f64,
        forces: &mut [f64],
        r: &mut [f64],
        active: &mut Vec<ActiveContact>,
        remainder: &mut Remainder,
    ) -> Pass {
        let n_cat = self.catenary.structure.dofs();
        let alpha = self.config.catenary.damping.alpha_1_s;
        let (r_cat, r_panto) = r.split_at_mut(n_cat);
        for (k, ri) in r_panto.iter_mut().enumerate() {
            let i = n_cat + k;
            *ri = self.mass_kg[i] * st.a[i] - self.load_n[i];
        }
        let s = &self.catenary.structure;
        let beta = self.config.catenary.damping.beta_s;
        let inertia = Inertia {
            mass_kg: &self.mass_kg[..n_cat],
            load_n: &self.load_n[..n_cat],
        };
        let pass = if self.linear_cables {
            let damping = Damping {
                alpha_1_s: alpha,
                beta_s: beta,
            };
            let slack = self
                .linear
                .set_forces(s, inertia, st, damping, remainder, r_cat);
            Pass {
                slack,
                rotation: 0.0,
                worst_n: 0.0,
            }
        } else {
            if self.one_pass {
                self.linear.record_droppers(s, &st.u, remainder);
            }
            let bars = &self.lag_bound.bars;
            inertia.set(st, alpha, r_cat);
            let beyond = &mut remainder.beyond;
            let (slack, rotation) = s.add_dynamic_force(bars, &st.u, &st.v, beta, r_cat, beyond);
            Pass {
                slack,
                rotation,
                worst_n: 0.0,
            }
        };
        for p in &self.pantographs {
            p.add_chain_force(&p.stiffness_n_m, &st.u, r);
            p.add_chain_force(&p.damping_n_s_m, &st.v, r);
        }
        self.contact(&st.u, t_s, forces, Some((r, -1.0)), active);
        if let Some(aero) = &self.aero {
            aero.add_forces(Some(&st.v[..n_cat]), t_s, true, -1.0, &mut r[..n_cat]);
        }
        Pass {
            worst_n: zero_fixed_rows(r, &self.free_mask),
            ..pass
        }
    }
}

/// What one evaluation of the residual found besides the residual itself.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct Pass {
    /// Slack droppers.
    pub(super) slack: usize,
    /// max ρ of [`super::stability::LagBound`] (0 with linear cables).
    pub(super) rotation: f64,
    /// Largest |residual| at a free degree of freedom, N (NaN if one is NaN).
    pub(super) worst_n: f64,
}

/// Zero the fixed rows of `r` and return the largest |r| of the others, N, or NaN if one is
/// NaN (for [`super::Run::converged`]). `keep` is the
/// [`free_mask`](super::free_dofs::free_mask) of the rows: each row's bits
/// are ANDed with it (+0 at a fixed row, the row itself at a free one). One pass as eight
/// independent maxima and eight sums of x·0 (zero, or NaN where x is not finite): branch-free,
/// so it vectorises. Only a non-finite sum takes the second, exact pass for the NaN.
fn zero_fixed_rows(r: &mut [f64], keep: &[u64]) -> f64 {
    let larger = |w: f64, x: f64| if x > w || x.is_nan() { x } else { w };
    let masked = |x: f64, k: u64| f64::from_bits(x.to_bits() & k);
    let (mut lanes, mut poison) = ([0.0f64; 8], [0.0f64; 8]);
    let (mut rows, mut masks) = (r.chunks_exact_mut(8), keep.chunks_exact(8));
    for (c, k) in (&mut rows).zip(&mut masks) {
        for l in 0..8 {
            let x = masked(c[l], k[l]);
            c[l] = x;
            let ax = x.abs();
            lanes[l] = if ax > lanes[l] { ax } else { lanes[l] };
            poison[l] += x * 0.0;
        }
    }
    let rest = rows.into_remainder().iter_mut().zip(masks.remainder());
    let rest = rest.fold(0.0, |w, (x, &k)| {
        *x = masked(*x, k);
        larger(w, x.abs())
    });
    if poison.iter().sum::<f64>().is_finite() {
        return lanes.into_iter().fold(rest, larger);
    }
    r.iter().fold(rest, |w, x| larger(w, x.abs()))
}

#[cfg(test)]
mod tests {
    use super::super::free_dofs::free_mask;
    use super::*;

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]
        /// The branch-free pass zeroes the fixed rows and finds the largest |r| of the others
        /// exactly as a plain loop does: NaN when a free row is NaN, ∞ when one is infinite and
        /// none NaN, whatever the fixed rows held.
        #[test]
        fn zero_fixed_rows_agrees_with_a_plain_loop(
            rows in proptest::collection::vec((0u8..8, -1e3f64..1e3, proptest::bool::ANY), 0..40),
        ) {
            let special = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0];
            let mut r: Vec<f64> = rows
                .iter()
                .map(|&(kind, x, _)| special.get(kind as usize).copied().unwrap_or(x))
                .collect();
            let fixed: Vec<bool> = rows.iter().map(|row| row.2).collect();
            let want_r: Vec<f64> = r.iter().zip(&fixed).map(|(&x, &f)| if f { 0.0 } else { x }).collect();
            let free = want_r.iter().zip(&fixed).filter(|p| !*p.1).map(|p| p.0.abs());
            let want = if free.clone().any(f64::is_nan) { f64::NAN } else { free.fold(0.0, f64::max) };
            let got = zero_fixed_rows(&mut r, &free_mask(&fixed));
            proptest::prop_assert!(got == want || (got.is_nan() && want.is_nan()), "{got} vs {want}");
            for (g, w) in r.iter().zip(&want_r) {
                proptest::prop_assert!(g.to_bits() == w.to_bits() || (g.is_nan() && w.is_nan()));
            }
        }
    }
}
