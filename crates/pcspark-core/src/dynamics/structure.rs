//! A generic 3-D finite-element structure of cables, trusses, bending stencils, springs and
//! lumped masses: the catenary of eq. 12 once its geometry is known. Three translational degrees
//! of freedom per node, `dof = 3·node + axis` (axis 0 along track, 1 lateral, 2 vertical up).

use super::element::{Axial, Bar, BarState, Bend, Chord};

/// Gravitational acceleration, m/s².
pub const GRAVITY_M_S2: f64 = 9.81;

/// Everything [`Structure::add_dynamic_force`] reads of one bar, in one compact record (the pass
/// streams these and the displacements, not the bars and node coordinates): the chord d₀ = X_b −
/// X_a, L₀ and E·A/L₀ of the exact force, the tangent at the reference state K₀ = k_g·I +
/// (k_m − k_g)·n₀n₀ᵀ (n₀ = d₀/|d₀|: 2 numbers instead of a 3×3 block), the coefficients of the
/// stability measure and the bar's place in a chain of consecutive wire elements.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceBar {
    /// d₀ = X_b − X_a, m.
    chord_m: [f64; 3],
    /// L₀, m.
    l0_m: f64,
    /// E·A/L₀, N/m.
    material_n_m: f64,
    /// k_g = N₀/l₀, N/m.
    geometric_n_m: f64,
    /// (k_m − k_g)/|d₀|², N/m³.
    material_excess_n_m3: f64,
    /// c·n_r, n_r the bar's unit direction in the stability measure's reference state (the
    /// state K_eff's tangent is taken at: d₀'s direction in calm air, the mean-wind
    /// equilibrium's in wind).
    stability: [f64; 3],
    /// At the first bar of a chain (bars i..i+len, not tension-only, nodes [a + k, a + k + 1]
    /// for bar i + k): len; 0 for every other bar.
    chain_len: usize,
}

impl ReferenceBar {
    /// The force on the bar's second node (minus that on its first) for the changes
    /// `du` = u_b − u_a, `dv` = v_b − v_a of its chord: the exact N·n + β·K₀·dv. With
    /// c²·sin²φ (φ the rotation from n_r: sin²φ = 1 − (n·n_r)²) and whether it is slack.
    #[inline(always)]
    fn force(
        &self,
        du: [f64; 3],
        dv: [f64; 3],
        beta_s: f64,
        tension_only: bool,
    ) -> ([f64; 3], f64, bool) {
        let d0 = self.chord_m;
        let d = [d0[0] + du[0], d0[1] + du[1], d0[2] + du[2]];
        let a = Axial::of_chord(&d, self.l0_m, self.material_n_m, tension_only);
        let per_l = a.force_n * a.inv_l;
        let rotation2 = self.rotation2(&d, a.inv_l);
        // K₀·dv = k_g·dv + (k_m − k_g)·n₀(n₀·dv).
        let along = self.material_excess_n_m3 * (d0[0] * dv[0] + d0[1] * dv[1] + d0[2] * dv[2]);
        let f = std::array::from_fn(|i| {
            per_l * d[i] + beta_s * (self.geometric_n_m * dv[i] + along * d0[i])
        });
        (f, rotation2, a.slack)
    }

    /// c²·sin²φ = c² − (c·n_r·n)² for the chord `d` of length 1/`inv_l`.
    #[inline(always)]
    fn rotation2(&self, d: &[f64; 3], inv_l: f64) -> f64 {
        let s = self.stability;
        let dot = (s[0] * d[0] + s[1] * d[1] + s[2] * d[2]) * inv_l;
        self.c2() - dot * dot
    }

    /// c².
    #[inline(always)]
    fn c2(&self) -> f64 {
        let s = self.stability;
        s[0] * s[0] + s[1] * s[1] + s[2] * s[2]
    }
}

/// The bars whose stability measure c·sin φ ([`Structure::add_dynamic_force`]) is at least
/// `limit`, ascending.
#[derive(Debug, Clone, PartialEq)]
pub struct BarsBeyond {
    /// The bound, dimensionless (`f64::INFINITY`: none listed).
    pub limit: f64,
    /// Indices of the bars.
    pub bars: Vec<u32>,
}

impl BarsBeyond {
    /// An empty list for the bound `limit`.
    pub fn new(limit: f64) -> BarsBeyond {
        BarsBeyond {
            limit,
            bars: Vec::new(),
        }
    }
}

/// A grounded linear spring on one degree of freedom.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spring {
    /// Degree of freedom.
    pub dof: usize,
    /// Stiffness, N/m.
    pub stiffness_n_m: f64,
}

/// The structure in its reference (shape-found, statically loaded) configuration.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Structure {
    /// Reference node positions X, m.
    pub coords: Vec<[f64; 3]>,
    /// Cable and dropper elements.
    pub bars: Vec<Bar>,
    /// Vertical string chords (vertical-plane model only).
    pub chords: Vec<Chord>,
    /// Bending stencils (transverse axes 1 and 2).
    pub bends: Vec<Bend>,
    /// Grounded springs; their force is k·u (u the displacement from X).
    pub springs: Vec<Spring>,
    /// Lumped mass per node, kg.
    pub mass_kg: Vec<f64>,
    /// Fixed degrees of freedom.
    pub fixed: Vec<bool>,
    /// Only the vertical degrees of freedom move (every along-track and lateral one is fixed,
    /// vertical-plane model; set by [`Self::keep_vertical_only`]): lateral bending, which would
    /// only load fixed rows, is skipped.
    vertical_only: bool,
    /// Constant external load per degree of freedom (gravity, balance weights, spring preload), N.
    pub load_n: Vec<f64>,
}

/// 3·node + axis: the numbering of a 3-D structure ([`Structure::dof`]).
#[inline(always)]
fn nodal_dof(node: usize, axis: usize) -> usize {
    3 * node + axis
}

impl Structure {
    /// Number of degrees of freedom: three per node, or in the vertical plane one per node and
    /// the held one ([`Self::dof`]).
    pub fn dofs(&self) -> usize {
        if self.vertical_only {
            self.coords.len() + 1
        } else {
            3 * self.coords.len()
        }
    }

    /// The degree of freedom of `node` along `axis` (0 along track, 1 lateral, 2 vertical):
    /// 3·node + axis. In the vertical plane ([`Self::vertical_only`]) only the vertical ones
    /// are kept, numbered by node, and every along-track and lateral one is the one held degree
    /// of freedom after them ([`Self::held_dof`]): fixed, its displacement always zero, so
    /// that the state vectors hold the moving degrees of freedom only.
    #[inline(always)]
    pub fn dof(&self, node: usize, axis: usize) -> usize {
        if self.vertical_only {
            self.vertical_dof(node, axis)
        } else {
            nodal_dof(node, axis)
        }
    }

    /// [`Self::dof`] in the vertical plane.
    #[inline(always)]
    fn vertical_dof(&self, node: usize, axis: usize) -> usize {
        if axis == 2 { node } else { self.held_dof() }
    }

    /// Whether only the vertical degrees of freedom are kept ([`Self::keep_vertical_only`]).
    pub fn vertical_only(&self) -> bool {
        self.vertical_only
    }

    /// The held degree of freedom of the vertical plane (see [`Self::dof`]).
    pub fn held_dof(&self) -> usize {
        self.coords.len()
    }

    /// Lumped mass of the node of every degree of freedom, kg (0 at the held one).
    pub fn dof_masses_kg(&self) -> Vec<f64> {
        let mut m = vec![0.0; self.dofs()];
        for (node, &mass) in self.mass_kg.iter().enumerate() {
            for axis in 0..3 {
                m[self.dof(node, axis)] = mass;
            }
        }
        if self.vertical_only {
            m[self.held_dof()] = 0.0;
        }
        m
    }

    /// Keep only the vertical degrees of freedom (every along-track and lateral one fixed at
    /// the reference state): the numbering of [`Self::dof`] with [`Self::vertical_only`].
    pub fn keep_vertical_only(&mut self) {
        let nodes = self.coords.len();
        self.fixed = (0..nodes)
            .map(|n| self.fixed[nodal_dof(n, 2)])
            .chain([true])
            .collect();
        self.load_n = (0..nodes)
            .map(|n| self.load_n[nodal_dof(n, 2)])
            .chain([0.0])
            .collect();
        for s in &mut self.springs {
            let (node, axis) = (s.dof / 3, s.dof % 3);
            s.dof = if axis == 2 { node } else { nodes };
        }
        self.vertical_only = true;
    }

    /// Add a node at `x` with no mass; returns its index.
    pub fn add_node(&mut self, x: [f64; 3]) -> usize {
        debug_assert!(!self.vertical_only, "nodes are added in 3-D");
        self.coords.push(x);
        self.mass_kg.push(0.0);
        self.fixed.extend([false; 3]);
        self.load_n.extend([0.0; 3]);
        self.coords.len() - 1
    }

    /// Add a lumped mass and its weight at `node`.
    pub fn add_mass(&mut self, node: usize, mass_kg: f64) {
        self.mass_kg[node] += mass_kg;
        let vertical = self.dof(node, 2);
        self.load_n[vertical] -= mass_kg * GRAVITY_M_S2;
    }

    /// Fix the degree of freedom of `node` along `axis`.
    pub fn fix(&mut self, node: usize, axis: usize) {
        let dof = self.dof(node, axis);
        self.fixed[dof] = true;
    }

    /// Chord from node `nodes[0]` to node `nodes[1]` at displacements `u`, m: the reference
    /// chord X_b − X_a plus u_b − u_a. Taken as these two differences, not as the difference of
    /// the two current positions, so that its rounding error is relative to the chord and not
    /// to the nodes' distance from the origin (kilometres along a line: a position's last bit
    /// there, ~10⁻¹² m, would be a strain of ~4·10⁻¹² on a 0.25 m element, an axial force of
    /// ~10⁻⁴ N, the static solve's tolerance).
    #[inline]
    pub fn chord_m(&self, nodes: [usize; 2], u: &[f64]) -> [f64; 3] {
        let [a, b] = nodes;
        let (xa, xb) = (self.coords[a], self.coords[b]);
        std::array::from_fn(|i| (xb[i] - xa[i]) + (u[self.dof(b, i)] - u[self.dof(a, i)]))
    }

    /// Length, direction and axial force of `bar` at displacements `u` (from [`Self::chord_m`]).
    #[inline]
    pub fn bar_state(&self, bar: &Bar, u: &[f64]) -> BarState {
        bar.state_of_chord(&self.chord_m(bar.nodes, u))
    }

    /// Internal force f_int(u) (elastic forces of bars, bends and springs), added into `out`.
    /// Returns the number of slack tension-only bars.
    pub fn add_internal_force(&self, u: &[f64], out: &mut [f64]) -> usize {
        let mut slack = 0;
        for bar in &self.bars {
            let [a, b] = bar.nodes;
            let s = self.bar_state(bar, u);
            slack += usize::from(s.slack);
            for axis in 0..3 {
                let f = s.force_n * s.n[axis];
                out[self.dof(a, axis)] -= f;
                out[self.dof(b, axis)] += f;
            }
        }
        let dof = |n, axis| self.dof(n, axis);
        self.add_chord_force(dof, |n| self.coords[n][2] + u[dof(n, 2)], 1.0, out);
        self.add_bending_force(
            dof,
            |n, axis| self.coords[n][axis] + u[dof(n, axis)],
            1.0,
            out,
        );
        for s in &self.springs {
            out[s.dof] += s.stiffness_n_m * u[s.dof];
        }
        slack
    }

    /// The per-bar constants of [`Self::add_dynamic_force`] at the reference state, with the
    /// stability-measure coefficient `c[bar]` and its directions at displacements `stability_u`
    /// (`None`: at the reference state).
    pub fn reference_bars(&self, c: &[f64], stability_u: Option<&[f64]>) -> Vec<ReferenceBar> {
        assert_eq!(c.len(), self.bars.len(), "one coefficient per bar");
        let mut refs: Vec<ReferenceBar> = self
            .bars
            .iter()
            .zip(c)
            .map(|(bar, &c)| {
                let [xa, xb] = bar.nodes.map(|n| self.coords[n]);
                let chord_m = std::array::from_fn(|i| xb[i] - xa[i]);
                let s = bar.state_of_chord(&chord_m);
                let [material, geometric] = bar.tangent_stiffness(&s);
                let n_r = stability_u.map_or(s.n, |u| self.bar_state(bar, u).n);
                ReferenceBar {
                    chord_m,
                    l0_m: bar.l0_m,
                    material_n_m: bar.ea_n / bar.l0_m,
                    geometric_n_m: geometric,
                    material_excess_n_m3: (material - geometric) / (s.l_m * s.l_m),
                    stability: n_r.map(|n| c * n),
                    chain_len: 0,
                }
            })
            .collect();
        let chained = |i: usize| {
            let bar = &self.bars[i];
            !bar.tension_only && bar.nodes[1] == bar.nodes[0] + 1
        };
        let mut i = 0;
        while i < self.bars.len() {
            let mut end = i + 1;
            if chained(i) {
                while end < self.bars.len()
                    && chained(end)
                    && self.bars[end].nodes[0] == self.bars[end - 1].nodes[1]
                {
                    end += 1;
                }
                refs[i].chain_len = end - i;
            }
            i = end;
        }
        refs
    }

    /// out += f_int(u) + β·K₀·v in one pass over the elements: the exact internal force and the
    /// stiffness-proportional damping force (K₀ of the bars from `refs`, made by
    /// [`Self::reference_bars`]; chords, bends and springs are linear, so theirs is their force
    /// at X + u + β·v). Returns the number of slack tension-only bars and max over the bars of
    /// c·sin φ, φ the bar's rotation from its reference direction (the one-pass stepping's
    /// stability measure); the bars whose measure is at least `beyond.limit` are listed in
    /// `beyond` (as [`Self::bars_beyond`] lists them). The wires' chains of consecutive
    /// elements are a streaming loop (see [`Self::add_chain_force`]), the other bars (droppers)
    /// one by one, both with the one kernel `ReferenceBar::force`.
    pub fn add_dynamic_force(
        &self,
        refs: &[ReferenceBar],
        u: &[f64],
        v: &[f64],
        beta_s: f64,
        out: &mut [f64],
        beyond: &mut BarsBeyond,
    ) -> (usize, f64) {
        if self.vertical_only {
            let dof = |n, axis| self.vertical_dof(n, axis);
            self.dynamic_force(dof, refs, u, v, beta_s, out, beyond)
        } else {
            self.dynamic_force(nodal_dof, refs, u, v, beta_s, out, beyond)
        }
    }

    /// [`Self::add_dynamic_force`] with the numbering `dof` ([`Self::dof`]) compiled in.
    #[allow(clippy::too_many_arguments)]
    fn dynamic_force(
        &self,
        dof: impl Fn(usize, usize) -> usize + Copy,
        refs: &[ReferenceBar],
        u: &[f64],
        v: &[f64],
        beta_s: f64,
        out: &mut [f64],
        beyond: &mut BarsBeyond,
    ) -> (usize, f64) {
        assert_eq!(
            refs.len(),
            self.bars.len(),
            "reference bars of this structure"
        );
        let (mut slack, mut rotation2) = (0, 0.0f64);
        beyond.bars.clear();
        let limit2 = beyond.limit * beyond.limit;
        let mut i = 0;
        while i < refs.len() {
            let len = refs[i].chain_len;
            let first = self.bars[i].nodes[0];
            if len > 0 {
                let r = &refs[i..i + len];
                let chain = Self::add_chain_force(r, first, u, v, beta_s, out, |k, r2| {
                    if r2 >= limit2 {
                        beyond.bars.push((i + k) as u32);
                    }
                });
                rotation2 = rotation2.max(chain);
                i += len;
                continue;
            }
            let bar = &self.bars[i];
            let [a, b] = bar.nodes;
            let du = std::array::from_fn(|k| u[dof(b, k)] - u[dof(a, k)]);
            let dv = std::array::from_fn(|k| v[dof(b, k)] - v[dof(a, k)]);
            let (f, r2, s) = refs[i].force(du, dv, beta_s, bar.tension_only);
            slack += usize::from(s);
            rotation2 = rotation2.max(r2);
            if r2 >= limit2 {
                beyond.bars.push(i as u32);
            }
            for k in 0..3 {
                out[dof(a, k)] -= f[k];
                out[dof(b, k)] += f[k];
            }
            i += 1;
        }
        let w = |n: usize, axis: usize| {
            let i = dof(n, axis);
            self.coords[n][axis] + u[i] + beta_s * v[i]
        };
        self.add_chord_force(dof, |n| w(n, 2), 1.0, out);
        self.add_bending_force(dof, w, 1.0, out);
        for s in &self.springs {
            out[s.dof] += s.stiffness_n_m * (u[s.dof] + beta_s * v[s.dof]);
        }
        (slack, rotation2.max(0.0).sqrt())
    }

    /// The bars whose stability measure c·sin φ of [`Self::add_dynamic_force`] is at least
    /// `out.limit` at displacements `u`, ascending, into `out`.
    pub fn bars_beyond(&self, refs: &[ReferenceBar], u: &[f64], out: &mut BarsBeyond) {
        let limit = out.limit;
        let out = &mut out.bars;
        out.clear();
        for (i, (r, bar)) in refs.iter().zip(&self.bars).enumerate() {
            if r.c2() < limit * limit {
                continue;
            }
            let [a, b] = bar.nodes;
            let d = std::array::from_fn(|k| r.chord_m[k] + (u[self.dof(b, k)] - u[self.dof(a, k)]));
            let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            if r.rotation2(&d, 1.0 / l) >= limit * limit {
                out.push(i as u32);
            }
        }
    }

    /// The forces of a chain of bars `refs` whose bar k joins nodes `first` + k and `first` +
    /// k + 1, added into `out`; returns max c²·sin²φ and gives `each(k, c²·sin²φ)` for every
    /// bar. Contiguous slices of u, v and out, node k
    /// receives (force of bar k − 1) − (force of bar k) in one update (the difference of two
    /// near-equal tensions first, then the sum), the previous bar's force and node values
    /// carried in registers.
    fn add_chain_force(
        refs: &[ReferenceBar],
        first: usize,
        u: &[f64],
        v: &[f64],
        beta_s: f64,
        out: &mut [f64],
        mut each: impl FnMut(usize, f64),
    ) -> f64 {
        let nodes = 3 * first..3 * (first + refs.len() + 1);
        let (u, v) = (&u[nodes.clone()], &v[nodes.clone()]);
        let (out, out_last) = out[nodes].split_at_mut(3 * refs.len());
        let triple = |x: &[f64]| [x[0], x[1], x[2]];
        let (mut ua, mut va) = (triple(u), triple(v));
        let (mut carry, mut rotation2) = ([0.0; 3], 0.0f64);
        let next = u[3..].chunks_exact(3).zip(v[3..].chunks_exact(3));
        let bars = refs.iter().zip(next).zip(out.chunks_exact_mut(3));
        for (bar, ((r, (ub, vb)), o)) in bars.enumerate() {
            let (ub, vb) = (triple(ub), triple(vb));
            let du = std::array::from_fn(|k| ub[k] - ua[k]);
            let dv = std::array::from_fn(|k| vb[k] - va[k]);
            let (f, r2, _) = r.force(du, dv, beta_s, false);
            rotation2 = rotation2.max(r2);
            each(bar, r2);
            for k in 0..3 {
                o[k] += carry[k] - f[k];
            }
            (carry, ua, va) = (f, ub, vb);
        }
        for k in 0..3 {
            out_last[k] += carry[k];
        }
        rotation2
    }

    /// Transverse axes of the bending stencils: lateral and vertical, or vertical only.
    fn bend_axes(&self) -> std::ops::Range<usize> {
        if self.vertical_only { 2..3 } else { 1..3 }
    }

    /// Chord forces `scale`·k·(z_b − z_a) for the vertical values `z(node)`.
    fn add_chord_force(
        &self,
        dof: impl Fn(usize, usize) -> usize,
        z: impl Fn(usize) -> f64,
        scale: f64,
        out: &mut [f64],
    ) {
        for c in &self.chords {
            let [a, b] = c.nodes;
            let f = scale * c.stiffness_n_m * (z(b) - z(a));
            out[dof(a, 2)] -= f;
            out[dof(b, 2)] += f;
        }
    }

    /// Bending forces `scale`·E·I·κ·∂κ/∂w for the transverse values `w(node, axis)`, both
    /// transverse axes at once in 3-D (adjacent in every array: one two-lane operation), see
    /// [`Self::add_bending_axes`].
    fn add_bending_force(
        &self,
        dof: impl Fn(usize, usize) -> usize,
        w: impl Fn(usize, usize) -> f64,
        scale: f64,
        out: &mut [f64],
    ) {
        if self.vertical_only {
            self.add_bending_axes::<1>(dof, 2, w, scale, out);
        } else {
            self.add_bending_axes::<2>(dof, 1, w, scale, out);
        }
    }

    /// Bending forces on the `N` axes from `first_axis`. The stencils of a wire overlap in two
    /// nodes (bend k + 1 = [b, c, d] after bend k = [a, b, c]): such a chain is one streaming
    /// loop in which each node's three contributions are summed in registers and written once,
    /// and w read once per node.
    fn add_bending_axes<const N: usize>(
        &self,
        dof: impl Fn(usize, usize) -> usize,
        first_axis: usize,
        w: impl Fn(usize, usize) -> f64,
        scale: f64,
        out: &mut [f64],
    ) {
        let overlaps = |p: &Bend, q: &Bend| q.nodes[0] == p.nodes[1] && q.nodes[1] == p.nodes[2];
        let values = |n: usize| -> [f64; N] { std::array::from_fn(|k| w(n, first_axis + k)) };
        let mut add = |n: usize, f: [f64; N]| {
            let first = dof(n, first_axis);
            let o = &mut out[first..first + N];
            o.iter_mut().zip(f).for_each(|(o, f)| *o += f);
        };
        for chain in self.bends.chunk_by(overlaps) {
            let [a, b, _] = chain[0].nodes;
            let (mut wa, mut wb) = (values(a), values(b));
            // Pending forces of the chain's last two nodes.
            let (mut fa, mut fb) = ([0.0; N], [0.0; N]);
            for bend in chain {
                let wc = values(bend.nodes[2]);
                let m: [f64; N] = std::array::from_fn(|k| {
                    scale * bend.weight * bend.curvature([wa[k], wb[k], wc[k]])
                });
                add(
                    bend.nodes[0],
                    std::array::from_fn(|k| fa[k] + m[k] * bend.coef[0]),
                );
                fa = std::array::from_fn(|k| fb[k] + m[k] * bend.coef[1]);
                fb = m.map(|m| m * bend.coef[2]);
                (wa, wb) = (wb, wc);
            }
            let [.., b, c] = chain[chain.len() - 1].nodes;
            add(b, fa);
            add(c, fb);
        }
    }

    /// 3×3 tangent blocks of every bar at displacements `u` (for [`Self::add_tangent_product`]).
    pub fn tangent_blocks(&self, u: &[f64]) -> Vec<[[f64; 3]; 3]> {
        self.bars
            .iter()
            .map(|bar| bar.tangent_block(&self.bar_state(bar, u)))
            .collect()
    }

    /// out += `scale`·K·x element by element, K the tangent whose bar blocks are `blocks`
    /// (fixed rows are not zeroed here). Cheaper than a sparse product when nearly all degrees
    /// of freedom are free: no index arrays. The vector is given element-wise, `x(dof)` (e.g.
    /// u + β·v without a scratch vector).
    pub fn add_tangent_product(
        &self,
        blocks: &[[[f64; 3]; 3]],
        x: impl Fn(usize) -> f64,
        scale: f64,
        out: &mut [f64],
    ) {
        for (bar, k) in self.bars.iter().zip(blocks) {
            let [a, b] = bar.nodes;
            let d = [
                x(self.dof(b, 0)) - x(self.dof(a, 0)),
                x(self.dof(b, 1)) - x(self.dof(a, 1)),
                x(self.dof(b, 2)) - x(self.dof(a, 2)),
            ];
            for i in 0..3 {
                let f = scale * (k[i][0] * d[0] + k[i][1] * d[1] + k[i][2] * d[2]);
                out[self.dof(a, i)] -= f;
                out[self.dof(b, i)] += f;
            }
        }
        let dof = |n, axis| self.dof(n, axis);
        self.add_chord_force(dof, |n| x(dof(n, 2)), scale, out);
        self.add_bending_force(dof, |n, axis| x(dof(n, axis)), scale, out);
        for s in &self.springs {
            out[s.dof] += scale * s.stiffness_n_m * x(s.dof);
        }
    }

    /// Tangent stiffness at `u` as (row, col, value) triplets of the full symmetric matrix,
    /// fixed degrees of freedom left out. Slack bars contribute explicit zeros so that the
    /// sparsity pattern never depends on the state.
    pub fn tangent_triplets(&self, u: &[f64]) -> Vec<(usize, usize, f64)> {
        let mut t = Vec::with_capacity(36 * self.bars.len() + 18 * self.bends.len());
        for bar in &self.bars {
            let [a, b] = bar.nodes;
            let k = bar.tangent_block(&self.bar_state(bar, u));
            for (i, row) in k.iter().enumerate() {
                for (j, &kij) in row.iter().enumerate() {
                    t.push((self.dof(a, i), self.dof(a, j), kij));
                    t.push((self.dof(b, i), self.dof(b, j), kij));
                    t.push((self.dof(a, i), self.dof(b, j), -kij));
                    t.push((self.dof(b, i), self.dof(a, j), -kij));
                }
            }
        }
        for c in &self.chords {
            let [a, b] = c.nodes.map(|n| self.dof(n, 2));
            let k = c.stiffness_n_m;
            t.extend([(a, a, k), (b, b, k), (a, b, -k), (b, a, -k)]);
        }
        for bend in &self.bends {
            for axis in self.bend_axes() {
                for (p, &np) in bend.nodes.iter().enumerate() {
                    for (q, &nq) in bend.nodes.iter().enumerate() {
                        t.push((
                            self.dof(np, axis),
                            self.dof(nq, axis),
                            bend.weight * bend.coef[p] * bend.coef[q],
                        ));
                    }
                }
            }
        }
        for s in &self.springs {
            t.push((s.dof, s.dof, s.stiffness_n_m));
        }
        t.retain(|&(i, j, _)| !self.fixed[i] && !self.fixed[j]);
        t
    }

    /// Out-of-balance force f_int(u) − load, with fixed degrees of freedom zeroed.
    pub fn static_residual(&self, u: &[f64]) -> Vec<f64> {
        let mut r = vec![0.0; self.dofs()];
        self.add_internal_force(u, &mut r);
        for (i, ri) in r.iter_mut().enumerate() {
            *ri = if self.fixed[i] {
                0.0
            } else {
                *ri - self.load_n[i]
            };
        }
        r
    }
}
