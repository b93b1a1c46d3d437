//! A generic 3-D finite-element structure of cables, trusses, bending stencils, springs and
//! lumped masses: the catenary of eq. 12 once its geometry is known. Three translational degrees
//! of freedom per node, `dof = 3·node + axis` (axis 0 along track, 1 lateral, 2 vertical up).

use super::element::{Bar, Bend, Chord};

/// Gravitational acceleration, m/s².
pub const GRAVITY_M_S2: f64 = 9.81;

/// Constants of one bar for [`Structure::add_dynamic_force`]: its tangent at the reference
/// state K₀ = k_g·I + (k_m − k_g)·n₀n₀ᵀ (n₀ = d₀/|d₀|, d₀ = X_b − X_a: 2 numbers instead of a
/// 3×3 block, less memory to stream per step) and the coefficients of the stability measure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceBar {
    /// k_g = N₀/l₀, N/m.
    pub geometric_n_m: f64,
    /// (k_m − k_g)/|d₀|², N/m³.
    pub material_excess_n_m3: f64,
    /// c².
    pub c2: f64,
    /// c²/|d₀|², 1/m².
    pub c2_per_l2: f64,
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
    /// vertical-plane model): lateral bending, which would only load fixed rows, is skipped.
    pub vertical_only: bool,
    /// Constant external load per degree of freedom (gravity, balance weights, spring preload), N.
    pub load_n: Vec<f64>,
}

impl Structure {
    /// Number of degrees of freedom.
    pub fn dofs(&self) -> usize {
        3 * self.coords.len()
    }

    /// Add a node at `x` with no mass; returns its index.
    pub fn add_node(&mut self, x: [f64; 3]) -> usize {
        self.coords.push(x);
        self.mass_kg.push(0.0);
        self.fixed.extend([false; 3]);
        self.load_n.extend([0.0; 3]);
        self.coords.len() - 1
    }

    /// Add a lumped mass and its weight at `node`.
    pub fn add_mass(&mut self, node: usize, mass_kg: f64) {
        self.mass_kg[node] += mass_kg;
        self.load_n[3 * node + 2] -= mass_kg * GRAVITY_M_S2;
    }

    /// Current position of `node` for displacements `u`.
    #[inline]
    pub fn position(&self, u: &[f64], node: usize) -> [f64; 3] {
        let x = self.coords[node];
        [
            x[0] + u[3 * node],
            x[1] + u[3 * node + 1],
            x[2] + u[3 * node + 2],
        ]
    }

    /// Internal force f_int(u) (elastic forces of bars, bends and springs), added into `out`.
    /// Returns the number of slack tension-only bars.
    pub fn add_internal_force(&self, u: &[f64], out: &mut [f64]) -> usize {
        let mut slack = 0;
        for bar in &self.bars {
            let [a, b] = bar.nodes;
            let s = bar.state(&self.position(u, a), &self.position(u, b));
            slack += usize::from(s.slack);
            for axis in 0..3 {
                let f = s.force_n * s.n[axis];
                out[3 * a + axis] -= f;
                out[3 * b + axis] += f;
            }
        }
        self.add_chord_force(|n| self.coords[n][2] + u[3 * n + 2], 1.0, out);
        self.add_bending_force(|n, axis| self.coords[n][axis] + u[3 * n + axis], 1.0, out);
        for s in &self.springs {
            out[s.dof] += s.stiffness_n_m * u[s.dof];
        }
        slack
    }

    /// The per-bar constants of [`Self::add_dynamic_force`] at the reference state, with the
    /// stability-measure coefficient `c[bar]`.
    pub fn reference_bars(&self, c: &[f64]) -> Vec<ReferenceBar> {
        self.bars
            .iter()
            .zip(c)
            .map(|(bar, &c)| {
                let [xa, xb] = bar.nodes.map(|n| self.coords[n]);
                let s = bar.state(&xa, &xb);
                let [material, geometric] = bar.tangent_stiffness(&s);
                let l2 = s.l_m * s.l_m;
                ReferenceBar {
                    geometric_n_m: geometric,
                    material_excess_n_m3: (material - geometric) / l2,
                    c2: c * c,
                    c2_per_l2: c * c / l2,
                }
            })
            .collect()
    }

    /// out += f_int(u) + β·K₀·v in one pass over the elements: the exact internal force and the
    /// stiffness-proportional damping force (K₀ of the bars from `refs`; chords, bends and
    /// springs are linear, so theirs is their force at X + u + β·v). Returns the number of slack
    /// tension-only bars and max over the bars of c·sin φ, φ the bar's rotation from its
    /// reference direction (the one-pass stepping's stability measure:
    /// sin²φ = 1 − (n·d₀)²/|d₀|², d₀ = X_b − X_a).
    pub fn add_dynamic_force(
        &self,
        refs: &[ReferenceBar],
        u: &[f64],
        v: &[f64],
        beta_s: f64,
        out: &mut [f64],
    ) -> (usize, f64) {
        let (mut slack, mut rotation2) = (0, 0.0f64);
        for (bar, r) in self.bars.iter().zip(refs) {
            let [a, b] = bar.nodes;
            let (xa, xb) = (self.coords[a], self.coords[b]);
            let d0: [f64; 3] = std::array::from_fn(|i| xb[i] - xa[i]);
            let d: [f64; 3] = std::array::from_fn(|i| d0[i] + u[3 * b + i] - u[3 * a + i]);
            let dv: [f64; 3] = std::array::from_fn(|i| v[3 * b + i] - v[3 * a + i]);
            let s = bar.state_of_chord(&d);
            slack += usize::from(s.slack);
            let dot = d0[0] * s.n[0] + d0[1] * s.n[1] + d0[2] * s.n[2];
            rotation2 = rotation2.max(r.c2 - r.c2_per_l2 * dot * dot);
            // K₀·dv = k_g·dv + (k_m − k_g)·n₀(n₀·dv), n₀ = d₀/|d₀|.
            let along = r.material_excess_n_m3 * (d0[0] * dv[0] + d0[1] * dv[1] + d0[2] * dv[2]);
            for i in 0..3 {
                let damping = r.geometric_n_m * dv[i] + along * d0[i];
                let f = s.force_n * s.n[i] + beta_s * damping;
                out[3 * a + i] -= f;
                out[3 * b + i] += f;
            }
        }
        let w = |n: usize, axis: usize| {
            let i = 3 * n + axis;
            self.coords[n][axis] + u[i] + beta_s * v[i]
        };
        self.add_chord_force(|n| w(n, 2), 1.0, out);
        self.add_bending_force(w, 1.0, out);
        for s in &self.springs {
            out[s.dof] += s.stiffness_n_m * (u[s.dof] + beta_s * v[s.dof]);
        }
        (slack, rotation2.max(0.0).sqrt())
    }

    /// Transverse axes of the bending stencils: lateral and vertical, or vertical only.
    fn bend_axes(&self) -> std::ops::Range<usize> {
        if self.vertical_only { 2..3 } else { 1..3 }
    }

    /// Chord forces `scale`·k·(z_b − z_a) for the vertical values `z(node)`.
    fn add_chord_force(&self, z: impl Fn(usize) -> f64, scale: f64, out: &mut [f64]) {
        for c in &self.chords {
            let [a, b] = c.nodes;
            let f = scale * c.stiffness_n_m * (z(b) - z(a));
            out[3 * a + 2] -= f;
            out[3 * b + 2] += f;
        }
    }

    /// Bending forces `scale`·E·I·κ·∂κ/∂w for the transverse values `w(node, axis)`.
    fn add_bending_force(&self, w: impl Fn(usize, usize) -> f64, scale: f64, out: &mut [f64]) {
        for bend in &self.bends {
            let [p, q, r] = bend.nodes;
            for axis in self.bend_axes() {
                // Written out rather than `nodes.map(..)`, whose closure the compiler has been
                // seen to leave out of line in the element pass.
                let m = scale * bend.weight * bend.curvature([w(p, axis), w(q, axis), w(r, axis)]);
                for k in 0..3 {
                    out[3 * bend.nodes[k] + axis] += m * bend.coef[k];
                }
            }
        }
    }

    /// 3×3 tangent blocks of every bar at displacements `u` (for [`Self::add_tangent_product`]).
    pub fn tangent_blocks(&self, u: &[f64]) -> Vec<[[f64; 3]; 3]> {
        self.bars
            .iter()
            .map(|bar| {
                bar.tangent_block(&bar.state(
                    &self.position(u, bar.nodes[0]),
                    &self.position(u, bar.nodes[1]),
                ))
            })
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
                x(3 * b) - x(3 * a),
                x(3 * b + 1) - x(3 * a + 1),
                x(3 * b + 2) - x(3 * a + 2),
            ];
            for i in 0..3 {
                let f = scale * (k[i][0] * d[0] + k[i][1] * d[1] + k[i][2] * d[2]);
                out[3 * a + i] -= f;
                out[3 * b + i] += f;
            }
        }
        self.add_chord_force(|n| x(3 * n + 2), scale, out);
        self.add_bending_force(|n, axis| x(3 * n + axis), scale, out);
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
            let s = bar.state(&self.position(u, a), &self.position(u, b));
            let k = bar.tangent_block(&s);
            for (i, row) in k.iter().enumerate() {
                for (j, &kij) in row.iter().enumerate() {
                    t.push((3 * a + i, 3 * a + j, kij));
                    t.push((3 * b + i, 3 * b + j, kij));
                    t.push((3 * a + i, 3 * b + j, -kij));
                    t.push((3 * b + i, 3 * a + j, -kij));
                }
            }
        }
        for c in &self.chords {
            let [a, b] = c.nodes.map(|n| 3 * n + 2);
            let k = c.stiffness_n_m;
            t.extend([(a, a, k), (b, b, k), (a, b, -k), (b, a, -k)]);
        }
        for bend in &self.bends {
            for axis in self.bend_axes() {
                for (p, &np) in bend.nodes.iter().enumerate() {
                    for (q, &nq) in bend.nodes.iter().enumerate() {
                        t.push((
                            3 * np + axis,
                            3 * nq + axis,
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
