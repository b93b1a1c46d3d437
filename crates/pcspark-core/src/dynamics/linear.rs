//! Linearised cables (`[simulation] linearised_cables = true`): the wire elements are
//! linearised about the shape-found static equilibrium (material + geometric stiffness at the
//! static tension, the tangent K₀ that K_eff is built from), so that only the droppers
//! (slackening, exact geometry) and the contact stay nonlinear. The internal force is
//!
//! f_int(u) ≈ f_int(0) + K₀·u + Σ_droppers N_d(u),  N_d(u) = f_d(u) − f_d(0) − K_d0·(u_b − u_a),
//!
//! with f_d the exact dropper force (tension only). With the Rayleigh damping C = αM + βK₀ the
//! stiffness and damping forces are one element pass, K₀·(u + β·u̇).
//!
//! Because everything but N_d and the contact is linear and K_eff is exactly its Jacobian, the
//! residual after a modified-Newton update Δ (u ← u − Δ, (K_eff + k_s·G·Gᵀ)·Δ = r) is known
//! without another pass over the elements:
//!
//! r(u − Δ) = N(u − Δ) − N(u) + Σ_p g_p·(P_p(u − Δ) − P_p(u) − [p active]·k_s·g_pᵀ(−Δ)),
//!
//! nonzero only at the droppers' and the contact points' degrees of freedom ([`Remainder`]).
//! A step is then one element pass and one pair of triangular solves, plus a further (rare)
//! solve whenever a dropper slackens or a head loses or regains contact so that the remainder
//! exceeds the tolerance. The same stepping serves the vertical-plane model, which is linear
//! apart from droppers and contact by construction.

use super::contact::SlackDropper;
use super::element::BarState;
use super::integrator::State;
use super::structure::{BarsBeyond, Structure};

/// One bar's linearisation at the reference state u_r (the static state u_r = 0, or the
/// mean-wind equilibrium of the exact cables' one-pass stepping in wind): a dropper's, or a
/// cable bar's iterated within a one-pass step ([`Remainder::iterate_bars`]).
#[derive(Debug, Clone, Copy, PartialEq)]
struct BarBasis {
    /// Index of the bar in `Structure::bars`.
    bar: usize,
    /// Force on its second node at u_r, N.
    force0_n: [f64; 3],
    /// Tangent block at u_r (zero when slack there).
    block: [[f64; 3]; 3],
    /// Chord change at u_r, u_r,b − u_r,a, m.
    shift_m: [f64; 3],
    /// Unit vector from the lower to the upper node at u_r.
    direction: [f64; 3],
    /// Axial stiffness E·A/L₀, N/m, when taut at u_r (its part of K_eff); 0 when slack there.
    axial_n_m: f64,
}

impl BarBasis {
    /// The linearisation of bar `bar` of `s` at displacements `reference_u` (`None`: u = 0).
    fn at(s: &Structure, bar: usize, reference_u: Option<&[f64]>) -> BarBasis {
        let b = &s.bars[bar];
        let [a, c] = b.nodes;
        let (st, shift_m) = match reference_u {
            Some(u) => (
                s.bar_state(b, u),
                std::array::from_fn(|i| u[s.dof(c, i)] - u[s.dof(a, i)]),
            ),
            None => (b.state(&s.coords[a], &s.coords[c]), [0.0; 3]),
        };
        BarBasis {
            bar,
            force0_n: force_vector(&st),
            block: b.tangent_block(&st),
            shift_m,
            direction: st.n,
            axial_n_m: if st.slack { 0.0 } else { b.ea_n / b.l0_m },
        }
    }

    /// N(u) = f(u) − f(u_r) − K_r·(u_b − u_a − (u_r,b − u_r,a)) on the bar's second node, and
    /// whether it is slack.
    fn nonlinear(&self, s: &Structure, u: &[f64]) -> ([f64; 3], bool) {
        let st = s.bar_state(&s.bars[self.bar], u);
        let f = force_vector(&st);
        let [a, b] = s.bars[self.bar].nodes;
        let du: [f64; 3] =
            std::array::from_fn(|i| u[s.dof(b, i)] - u[s.dof(a, i)] - self.shift_m[i]);
        let k = &self.block;
        let out = std::array::from_fn(|i| {
            f[i] - self.force0_n[i] - (k[i][0] * du[0] + k[i][1] * du[1] + k[i][2] * du[2])
        });
        (out, st.slack)
    }
}

/// M·(a + α·v) − f_ext + f_int(0) + K₀·x for the vertical plane's catenary, in one pass over
/// its degrees of freedom, which are numbered node by node along the wires
/// ([`Structure::dof`]): chords, droppers and bends couple a row to the rows a few places away,
/// so K₀ is banded. Each offset that at least a quarter of the rows use is kept as a whole
/// diagonal (zeros where a row lacks it), a loop over contiguous arrays that vectorises; the
/// other entries (droppers, supports, wire ends) are kept as a list. K₀ leaves out the fixed
/// degrees of freedom (they never move, and the residual zeroes their rows, which this pass
/// leaves to it).
#[derive(Debug, Clone, PartialEq)]
struct BandedStiffness {
    /// Lumped mass of each row, kg.
    mass_kg: Vec<f64>,
    /// f_int(0) − f_ext of each row (the static out-of-balance force, about zero), N.
    out_of_balance_n: Vec<f64>,
    /// (offset o, K₀[k][k + o] for every row k, N/m).
    diagonals: Vec<(isize, Vec<f64>)>,
    /// The other entries: (row, column, K₀ in N/m).
    scattered: Vec<(u32, u32, f64)>,
}

impl BandedStiffness {
    /// From the triplets of K₀ (fixed degrees of freedom left out; duplicates are summed), the
    /// nodal masses and f_int(0) − f_ext of every degree of freedom of `s`.
    fn new(s: &Structure, k0: &[(usize, usize, f64)], out_of_balance_n: &[f64]) -> Self {
        let n = s.dofs();
        let mut by_offset: std::collections::BTreeMap<isize, Vec<(usize, f64)>> =
            std::collections::BTreeMap::new();
        for &(i, j, v) in k0 {
            by_offset
                .entry(j as isize - i as isize)
                .or_default()
                .push((i, v));
        }
        let (mut diagonals, mut scattered) = (Vec::new(), Vec::new());
        for (offset, entries) in by_offset {
            let mut d = vec![0.0; n];
            let mut used = vec![false; n];
            for &(k, v) in &entries {
                d[k] += v;
                used[k] = true;
            }
            if 4 * used.iter().filter(|&&u| u).count() >= n {
                diagonals.push((offset, d));
            } else {
                let at = |k: usize| (k as u32, (k as isize + offset) as u32, d[k]);
                scattered.extend((0..n).filter(|&k| used[k]).map(at));
            }
        }
        BandedStiffness {
            mass_kg: s.dof_masses_kg(),
            out_of_balance_n: out_of_balance_n.to_vec(),
            diagonals,
            scattered,
        }
    }

    /// out = M·(a + α·v) − f_ext + f_int(0) + K₀·(u + β·v) at every row (the fixed ones are
    /// the residual's to zero; [`Inertia`] in the same pass); `x` is scratch.
    fn set(&self, st: &State, damping: Damping, x: &mut Vec<f64>, out: &mut [f64]) {
        let n = self.mass_kg.len();
        let (u, v, a) = (&st.u[..n], &st.v[..n], &st.a[..n]);
        let out = &mut out[..n];
        x.resize(n, 0.0);
        let rows = out.iter_mut().zip(x.iter_mut());
        let state = u.iter().zip(v).zip(a);
        let constants = self.mass_kg.iter().zip(&self.out_of_balance_n);
        for (((o, xk), ((&u, &v), &a)), (&m, &f0)) in rows.zip(state).zip(constants) {
            *xk = u + damping.beta_s * v;
            *o = m * (a + damping.alpha_1_s * v) + f0;
        }
        let n = n as isize;
        for (offset, d) in &self.diagonals {
            // The rows k with 0 ≤ k + offset < n.
            let (lo, hi) = ((-offset).clamp(0, n), (n - offset).clamp(0, n));
            let xs = &x[(lo + offset) as usize..(hi + offset) as usize];
            let (lo, hi) = (lo as usize, hi as usize);
            for ((o, dk), xk) in out[lo..hi].iter_mut().zip(&d[lo..hi]).zip(xs) {
                *o += dk * xk;
            }
        }
        for &(k, c, v) in &self.scattered {
            out[k as usize] += v * x[c as usize];
        }
    }
}

/// Rayleigh damping C = α·M + β·K₀.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Damping {
    /// α, 1/s.
    pub alpha_1_s: f64,
    /// β, s.
    pub beta_s: f64,
}

/// The catenary's inertia, mass-proportional damping and constant load: the residual's
/// M·(a + α·v) − f_ext.
#[derive(Debug, Clone, Copy)]
pub struct Inertia<'a> {
    /// Lumped mass per degree of freedom, kg.
    pub mass_kg: &'a [f64],
    /// Constant external load per degree of freedom, N.
    pub load_n: &'a [f64],
}

impl Inertia<'_> {
    /// out = M·(a + α·v) − f_ext at every degree of freedom of `out`.
    pub fn set(&self, st: &State, alpha_1_s: f64, out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.mass_kg[i] * (st.a[i] + alpha_1_s * st.v[i]) - self.load_n[i];
        }
    }
}

/// How M·(a + α·v) − f_ext + f_int(0) + K₀·x is evaluated.
#[derive(Debug, Clone, PartialEq)]
enum LinearForce {
    /// As a banded matrix, for the vertical plane (measured in `docs/dynamics.md`).
    Banded(BandedStiffness),
    /// Element by element with the bars' tangent blocks, when most degrees of freedom are free
    /// (3-D linearised cables): the blocks are less to stream per step than the diagonals of
    /// the 3-D K₀, some twenty with many zeros (measured: the product 45 % slower as
    /// [`BandedStiffness`]).
    Elements {
        /// f_int(0) per catenary degree of freedom, N.
        static_force_n: Vec<f64>,
        /// Tangent block of every bar at u = 0.
        blocks: Vec<[[f64; 3]; 3]>,
    },
}

/// The constant data of the linearised internal force.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearised {
    /// M·(a + α·v) − f_ext + f_int(0) + K₀·x.
    force: LinearForce,
    droppers: Vec<BarBasis>,
}

impl Linearised {
    /// Linearise `s` about u = 0; `dropper_bars` are the indices of the nonlinear bars and
    /// `blocks` the tangent blocks of every bar at u = 0. The droppers' remainder is taken
    /// about `dropper_reference_u` (`None`: u = 0), the state of K_eff's tangent; the linear
    /// force ([`Self::set_forces`]) needs u = 0 (the exact cables use only the droppers).
    pub fn new(
        s: &Structure,
        dropper_bars: &[usize],
        blocks: &[[[f64; 3]; 3]],
        dropper_reference_u: Option<&[f64]>,
    ) -> Linearised {
        let zero = vec![0.0; s.dofs()];
        let mut static_force_n = vec![0.0; s.dofs()];
        s.add_internal_force(&zero, &mut static_force_n);
        let droppers = dropper_bars
            .iter()
            .map(|&bar| BarBasis::at(s, bar, dropper_reference_u))
            .collect();
        Linearised {
            force: if s.vertical_only() {
                let out_of_balance: Vec<f64> = static_force_n
                    .iter()
                    .zip(&s.load_n)
                    .map(|(f, l)| f - l)
                    .collect();
                LinearForce::Banded(BandedStiffness::new(
                    s,
                    &s.tangent_triplets(&zero),
                    &out_of_balance,
                ))
            } else {
                LinearForce::Elements {
                    static_force_n,
                    blocks: blocks.to_vec(),
                }
            },
            droppers,
        }
    }

    /// Number of nonlinear droppers (the length of a [`Remainder`]'s force record).
    pub fn dropper_count(&self) -> usize {
        self.droppers.len()
    }

    /// out = M·(a + α·v) − f_ext + f_int(0) + K₀·(u + β·v) + Σ N_d(u) for the catenary at
    /// its free degrees of freedom (the fixed rows are left to be zeroed); each N_d and slack
    /// state is stored in `rem` for [`Remainder::update`]. Returns the number of slack
    /// droppers.
    pub fn set_forces(
        &self,
        s: &Structure,
        inertia: Inertia,
        st: &State,
        damping: Damping,
        rem: &mut Remainder,
        out: &mut [f64],
    ) -> usize {
        let u = &st.u[..];
        match &self.force {
            LinearForce::Banded(k) => k.set(st, damping, &mut rem.scratch, out),
            LinearForce::Elements {
                static_force_n,
                blocks,
            } => {
                inertia.set(st, damping.alpha_1_s, out);
                for (o, f) in out.iter_mut().zip(static_force_n) {
                    *o += f;
                }
                let (v, beta_s) = (&st.v, damping.beta_s);
                s.add_tangent_product(blocks, |i| u[i] + beta_s * v[i], 1.0, out);
            }
        }
        let mut slack = 0;
        for (k, d) in self.droppers.iter().enumerate() {
            let (f, is_slack) = d.nonlinear(s, u);
            slack += usize::from(is_slack);
            add_pair(s, d.bar, &f, out);
            rem.nonlinear[k] = f;
            rem.slack[k] = is_slack;
        }
        slack
    }

    /// Record N_d and the slack state of every dropper at `u` in `rem` (the exact cables'
    /// one-pass stepping, whose internal force comes from the exact elements).
    pub fn record_droppers(&self, s: &Structure, u: &[f64], rem: &mut Remainder) {
        for (k, d) in self.droppers.iter().enumerate() {
            let (f, is_slack) = d.nonlinear(s, u);
            rem.nonlinear[k] = f;
            rem.slack[k] = is_slack;
        }
    }
}

/// The residual left by a modified-Newton update of the linearised model (module docs). A
/// dropper slack at the start of an update is taken out of the Newton matrix as a rank-one
/// Woodbury term −(E·A/L₀)·g·gᵀ ([`SlackDropper`]); its change −(E·A/L₀)·g·(gᵀΔ) enters the
/// remainder.
#[derive(Debug, Clone, PartialEq)]
pub struct Remainder {
    /// N_d of every dropper at the current displacements.
    pub nonlinear: Vec<[f64; 3]>,
    /// Whether each dropper is slack at the current displacements.
    slack: Vec<bool>,
    /// The Woodbury terms of the slack droppers for the next update ([`Self::prepare`]).
    pub terms: Vec<SlackDropper>,
    /// gᵀΔ of every term in the last update.
    applied: Vec<f64>,
    /// The cable bars beyond the one-pass stability bound that the last element pass found.
    pub beyond: BarsBeyond,
    /// Cable bars beyond the one-pass stability bound in this step, iterated like the droppers
    /// (their exact force's change over an update enters the remainder), with N(u) of each.
    iterated: Vec<(BarBasis, [f64; 3])>,
    /// Scratch of [`Linearised::set_forces`] (u + β·v in the vertical plane).
    scratch: Vec<f64>,
}

impl Remainder {
    /// Scratch for the droppers of `lin` and the cable bars beyond the stability bound
    /// `limit` (dimensionless, [`BarsBeyond`]).
    pub fn new(lin: &Linearised, limit: f64) -> Remainder {
        let n = lin.dropper_count();
        Remainder {
            nonlinear: vec![[0.0; 3]; n],
            slack: vec![false; n],
            terms: Vec::new(),
            applied: Vec::new(),
            beyond: BarsBeyond::new(limit),
            iterated: Vec::new(),
            scratch: Vec::new(),
        }
    }

    /// The Woodbury terms of the droppers slack now (g without the `fixed` degrees of freedom,
    /// which K_eff decouples: the update never moves them).
    pub fn prepare(&mut self, lin: &Linearised, s: &Structure, fixed: &[bool]) {
        self.terms.clear();
        for (k, d) in lin.droppers.iter().enumerate() {
            // A dropper slack at K_eff's state has no stiffness there to take out.
            if self.slack[k] && d.axial_n_m > 0.0 {
                let [a, b] = s.bars[d.bar].nodes;
                let n = d.direction;
                let g = std::array::from_fn(|i| {
                    let (dof, c) = if i < 3 {
                        (s.dof(b, i), n[i])
                    } else {
                        (s.dof(a, i - 3), -n[i - 3])
                    };
                    (dof, if fixed[dof] { 0.0 } else { c })
                });
                self.terms.push(SlackDropper {
                    dropper: k,
                    g,
                    stiffness_n_m: d.axial_n_m,
                });
            }
        }
    }

    /// Iterate the cable bars of [`Self::beyond`] within this step (none: the plain one-pass
    /// step), linearised about `reference_u` (K_eff's state; `None`: u = 0), their N recorded
    /// at `u`.
    pub fn iterate_bars(&mut self, s: &Structure, u: &[f64], reference_u: Option<&[f64]>) {
        self.iterated.clear();
        self.iterated.extend(self.beyond.bars.iter().map(|&bar| {
            let basis = BarBasis::at(s, bar as usize, reference_u);
            (basis, basis.nonlinear(s, u).0)
        }));
    }

    /// Record gᵀΔ of every term for the update Δ just solved.
    pub fn record_update(&mut self, delta: &[f64]) {
        self.applied.clear();
        self.applied.extend(
            self.terms
                .iter()
                .map(|t| t.g.iter().map(|&(d, c)| c * delta[d]).sum::<f64>()),
        );
    }

    /// Add N(u) − N(u_previous) and the slack terms' change into `r` (zero elsewhere) and record
    /// N(u); returns the number of slack droppers.
    pub fn update(&mut self, lin: &Linearised, s: &Structure, u: &[f64], r: &mut [f64]) -> usize {
        let mut slack = 0;
        for (k, d) in lin.droppers.iter().enumerate() {
            let (f, is_slack) = d.nonlinear(s, u);
            slack += usize::from(is_slack);
            let change = std::array::from_fn(|i| f[i] - self.nonlinear[k][i]);
            add_pair(s, d.bar, &change, r);
            self.nonlinear[k] = f;
            self.slack[k] = is_slack;
        }
        for (d, nonlinear) in &mut self.iterated {
            let f = d.nonlinear(s, u).0;
            let change = std::array::from_fn(|i| f[i] - nonlinear[i]);
            add_pair(s, d.bar, &change, r);
            *nonlinear = f;
        }
        for (t, &gd) in self.terms.iter().zip(&self.applied) {
            for &(dof, c) in &t.g {
                r[dof] -= t.stiffness_n_m * gd * c;
            }
        }
        slack
    }

    /// Largest |r| at the degrees of freedom of the droppers and the iterated bars that are not
    /// `fixed`, zeroing fixed ones.
    pub fn worst(&self, lin: &Linearised, s: &Structure, fixed: &[bool], r: &mut [f64]) -> f64 {
        let mut worst = 0.0f64;
        let bars = lin
            .droppers
            .iter()
            .chain(self.iterated.iter().map(|b| &b.0));
        for d in bars {
            for node in s.bars[d.bar].nodes {
                for dof in (0..3).map(|axis| s.dof(node, axis)) {
                    if fixed[dof] {
                        r[dof] = 0.0;
                    }
                    worst = worst.max(r[dof].abs());
                }
            }
        }
        worst
    }
}

fn force_vector(st: &BarState) -> [f64; 3] {
    st.n.map(|n| st.force_n * n)
}

/// out[b] += f, out[a] −= f for the nodes a, b of `bar`.
fn add_pair(s: &Structure, bar: usize, f: &[f64; 3], out: &mut [f64]) {
    let [a, b] = s.bars[bar].nodes;
    for i in 0..3 {
        out[s.dof(a, i)] -= f[i];
        out[s.dof(b, i)] += f[i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::Config;
    use crate::dynamics::catenary::Catenary;

    /// A bar's linearisation about a displaced reference state u_r (the mean-wind equilibrium
    /// of a one-pass run in wind): N(u_r) = 0 and N second order about u_r (halving the
    /// offset quarters N), the same as about u = 0 when u_r = 0, and a dropper slack at u_r
    /// has no stiffness in the basis (coarse 3-span 2002 catenary: every dropper and the
    /// first contact-wire bar).
    #[test]
    fn bar_basis_is_a_tangent_linearisation_about_its_reference_state() {
        let text = include_str!("../../../../python/pcspark/data/en50318_2002.toml");
        let mut cat = Config::from_toml(text).unwrap().catenary;
        cat.spans = Some(3);
        let catenary = Catenary::build(&cat, 1.0).unwrap();
        let s = &catenary.structure;
        let n = s.dofs();
        let wave = |c: f64, amplitude: f64| -> Vec<f64> {
            (0..n).map(|i| amplitude * (c * i as f64).sin()).collect()
        };
        let (u_r, delta) = (wave(0.29, 0.03), wave(0.71, 1e-3));
        let bars: Vec<usize> = catenary.droppers.iter().map(|d| d.bar).chain([0]).collect();
        let size = |f: [f64; 3]| f.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mut taut_checked = 0;
        for &bar in &bars {
            let basis = BarBasis::at(s, bar, Some(&u_r));
            let (at_ref, slack) = basis.nonlinear(s, &u_r);
            assert!(size(at_ref) < 1e-9, "bar {bar}: N(u_r) = {at_ref:?}");
            if slack {
                assert_eq!(basis.axial_n_m, 0.0, "bar {bar}: slack at u_r");
                continue;
            }
            let offset =
                |e: f64| -> Vec<f64> { u_r.iter().zip(&delta).map(|(a, d)| a + e * d).collect() };
            let (big, small) = (
                basis.nonlinear(s, &offset(1.0)).0,
                basis.nonlinear(s, &offset(0.5)).0,
            );
            let ratio = size(big) / size(small);
            assert!(
                (3.5..4.5).contains(&ratio),
                "bar {bar}: N ratio {ratio} for halved offsets"
            );
            taut_checked += 1;
            let zero = vec![0.0; n];
            assert_eq!(
                BarBasis::at(s, bar, Some(&zero)),
                BarBasis::at(s, bar, None)
            );
        }
        assert!(taut_checked > 3, "taut bars checked: {taut_checked}");
    }

    /// The banded evaluation M·(a + α·v) − f_ext + f_int(0) + K₀·(u + β·v) equals the
    /// straightforward one (the dense inertia loop, the exact internal force at u = 0 and the
    /// element loop over every bar's 3×3 tangent block, chord, bend and spring) at every free
    /// row to rounding; pseudo-random u, v and a, zero at the fixed degrees of freedom, which
    /// never move (coarse 5-span 2002 catenary, 3-D and vertical plane: the band holds for
    /// any numbering, the vertical plane's keeps it narrow; about 0.1 s).
    #[test]
    fn banded_stiffness_product_equals_the_element_loop() {
        let text = include_str!("../../../../python/pcspark/data/en50318_2002.toml");
        let mut cat = Config::from_toml(text).unwrap().catenary;
        cat.spans = Some(5);
        for vertical_plane in [false, true] {
            let mut catenary = Catenary::build(&cat, 1.0).unwrap();
            if vertical_plane {
                catenary = catenary.into_vertical_plane();
            }
            let s = &catenary.structure;
            let n = s.dofs();
            let zero = vec![0.0; n];
            let blocks = s.tangent_blocks(&zero);
            let mut f0 = vec![0.0; n];
            s.add_internal_force(&zero, &mut f0);
            let out_of_balance: Vec<f64> = f0.iter().zip(&s.load_n).map(|(f, l)| f - l).collect();
            let k = BandedStiffness::new(s, &s.tangent_triplets(&zero), &out_of_balance);
            let moving = |i: usize, x: f64| if s.fixed[i] { 0.0 } else { x };
            let wave = |c: f64, amplitude: f64| -> Vec<f64> {
                (0..n)
                    .map(|i| moving(i, amplitude * (c * i as f64).sin()))
                    .collect()
            };
            let mut st = State::at_rest(n);
            (st.u, st.v, st.a) = (wave(0.37, 0.02), wave(0.91, 1.0), wave(0.53, 30.0));
            let damping = Damping {
                alpha_1_s: 0.3,
                beta_s: 2e-3,
            };
            let mass_kg = s.dof_masses_kg();
            let inertia = Inertia {
                mass_kg: &mass_kg,
                load_n: &s.load_n,
            };
            let mut expected = vec![0.0; n];
            inertia.set(&st, damping.alpha_1_s, &mut expected);
            for (e, f) in expected.iter_mut().zip(&f0) {
                *e += f;
            }
            let x = |i: usize| st.u[i] + damping.beta_s * st.v[i];
            s.add_tangent_product(&blocks, x, 1.0, &mut expected);
            let mut got = vec![0.0; n];
            k.set(&st, damping, &mut Vec::new(), &mut got);
            let scale = expected.iter().fold(0.0f64, |w, f| w.max(f.abs()));
            assert!(scale > 1.0, "a test state that moves the wires: {scale} N");
            for i in (0..n).filter(|&i| !s.fixed[i]) {
                let want = expected[i];
                assert!(
                    (got[i] - want).abs() <= 1e-11 * scale,
                    "vertical plane {vertical_plane}, dof {i}: {} N, element loop {want} N",
                    got[i]
                );
            }
        }
    }
}
