//! Element kernels of the catenary (seed paper eq. 12, section 3.1): the geometrically exact
//! two-node cable (bar) element for contact and messenger wire, the tension-only truss for the
//! droppers, and a rotation-free bending stencil that adds the wires' E·I.
//!
//! Cable element, total Lagrangian with the exact length: for nodes at positions x₁, x₂,
//! l = |x₂ − x₁|, n = (x₂ − x₁)/l, axial force N = E·A·(l − L₀)/L₀ (L₀ the unstrained length
//! found by shape-finding). Internal force f₂ = −f₁ = N·n; tangent
//! K = (E·A/L₀)·n nᵀ + (N/l)·(I − n nᵀ) (material + geometric stiffness). This is the large-
//! displacement string of Song et al. 2015 (reference notes S4 §3.2) in 3-D: arbitrary rigid
//! rotations are exact, so stagger and lateral motion fit the same model. A dropper is the same
//! element with N = 0 and K = 0 when l ≤ L₀ (slack).
//!
//! Bending: at an interior wire node with neighbour spacings h_l, h_r, the curvature of the
//! transverse coordinate w ∈ {y, z} is κ = 2/(h_l+h_r)·((w₊ − w)/h_r − (w − w₋)/h_l) and the energy
//! ½·E·I·κ²·(h_l+h_r)/2. It is quadratic in the positions (a constant stiffness), exact for the
//! small slopes of a catenary (< 0.05 rad; the neglected terms are O(slope²)), and gives the
//! continuum dispersion ω² = (T k² + E·I k⁴)/ρ (tested in `tests/dynamics_analytic.rs`).

/// A two-node cable/truss element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bar {
    /// Node indices.
    pub nodes: [usize; 2],
    /// Unstrained length L₀, m.
    pub l0_m: f64,
    /// Axial stiffness E·A, N.
    pub ea_n: f64,
    /// `true` for a dropper: no force in compression.
    pub tension_only: bool,
}

/// State of one bar at given node positions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarState {
    /// Unit vector from node 0 to node 1.
    pub n: [f64; 3],
    /// Current length, m.
    pub l_m: f64,
    /// Axial force (tension positive), N.
    pub force_n: f64,
    /// `true` when a tension-only bar is slack.
    pub slack: bool,
}

/// The exact axial state of a bar, the one kernel of every bar force (the direction is left as
/// the chord times 1/l, so that a caller needing only N·n = (N/l)·d does no further division).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axial {
    /// Current length l = |d|, m.
    pub l_m: f64,
    /// 1/l, 1/m.
    pub inv_l: f64,
    /// Axial force N = (E·A/L₀)·(l − L₀), zero when slack, N.
    pub force_n: f64,
    /// A tension-only bar with l ≤ L₀.
    pub slack: bool,
}

impl Axial {
    /// State for the chord `d` of a bar of unstrained length `l0_m` and axial stiffness
    /// `material_n_m` = E·A/L₀ (one square root and one division).
    #[inline(always)]
    pub fn of_chord(d: &[f64; 3], l0_m: f64, material_n_m: f64, tension_only: bool) -> Axial {
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let force = material_n_m * (l - l0_m);
        let slack = tension_only && force <= 0.0;
        Axial {
            l_m: l,
            inv_l: 1.0 / l,
            force_n: if slack { 0.0 } else { force },
            slack,
        }
    }
}

impl Bar {
    /// Length, direction and axial force at positions `a`, `b` of its two nodes.
    pub fn state(&self, a: &[f64; 3], b: &[f64; 3]) -> BarState {
        self.state_of_chord(&[b[0] - a[0], b[1] - a[1], b[2] - a[2]])
    }

    /// Length, direction and axial force for the chord `d` from its first to its second node.
    #[inline]
    pub fn state_of_chord(&self, d: &[f64; 3]) -> BarState {
        let a = Axial::of_chord(d, self.l0_m, self.ea_n / self.l0_m, self.tension_only);
        BarState {
            n: d.map(|di| di * a.inv_l),
            l_m: a.l_m,
            force_n: a.force_n,
            slack: a.slack,
        }
    }

    /// The material and geometric stiffness (E·A/L₀, N/l) of the tangent, N/m (zero when slack):
    /// K = material·n nᵀ + geometric·(I − n nᵀ).
    pub fn tangent_stiffness(&self, s: &BarState) -> [f64; 2] {
        if s.slack {
            [0.0; 2]
        } else {
            [self.ea_n / self.l0_m, s.force_n / s.l_m]
        }
    }

    /// The 3×3 block K of the tangent [[K, −K], [−K, K]].
    pub fn tangent_block(&self, s: &BarState) -> [[f64; 3]; 3] {
        let [material, geometric] = self.tangent_stiffness(s);
        let mut k = [[0.0; 3]; 3];
        for (i, row) in k.iter_mut().enumerate() {
            for (j, kij) in row.iter_mut().enumerate() {
                let nn = s.n[i] * s.n[j];
                *kij = material * nn + geometric * (if i == j { 1.0 } else { 0.0 } - nn);
            }
        }
        k
    }

    /// Unstrained length that carries `force_n` at length `l_m`: L₀ = l·EA/(EA + N).
    pub fn unstrained_length_m(l_m: f64, force_n: f64, ea_n: f64) -> f64 {
        l_m * ea_n / (ea_n + force_n)
    }
}

/// A taut-string chord between two nodes for the vertical-plane model: vertical force
/// f_b = −f_a = (N₀/l₀)·(z_b − z_a) with N₀/l₀ the static geometric stiffness of the cable
/// element it replaces (N₀ = H·l₀/Δx, so N₀/l₀ = H/Δx). This is the classical string with
/// constant horizontal tension H: it equals the cable's vertical force exactly in the static
/// state and drops the axial (E·A) stretching, whose effect on the vertical force is of second
/// order in the wire slopes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chord {
    /// Node indices.
    pub nodes: [usize; 2],
    /// Vertical stiffness H/Δx, N/m.
    pub stiffness_n_m: f64,
}

/// Rotation-free bending stencil of one interior wire node (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bend {
    /// Previous, centre and next node.
    pub nodes: [usize; 3],
    /// Curvature coefficients: κ = Σ c_k·w_k, 1/m².
    pub coef: [f64; 3],
    /// E·I·(h_l + h_r)/2, N·m³.
    pub weight: f64,
}

impl Bend {
    /// Stencil at a node with spacings `h_left_m`, `h_right_m` and bending stiffness `ei_n_m2`.
    pub fn new(nodes: [usize; 3], h_left_m: f64, h_right_m: f64, ei_n_m2: f64) -> Bend {
        let s = 2.0 / (h_left_m + h_right_m);
        let coef = [s / h_left_m, -s / h_left_m - s / h_right_m, s / h_right_m];
        Bend {
            nodes,
            coef,
            weight: ei_n_m2 * 0.5 * (h_left_m + h_right_m),
        }
    }

    /// Curvature of the values `w` at the three nodes, 1/m.
    pub fn curvature(&self, w: [f64; 3]) -> f64 {
        self.coef[0] * w[0] + self.coef[1] * w[1] + self.coef[2] * w[2]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bar_tangent_matches_finite_difference_of_force() {
        let bar = Bar {
            nodes: [0, 1],
            l0_m: 0.49,
            ea_n: 1.5e7,
            tension_only: false,
        };
        let a = [0.0, 0.0, 0.0];
        let b = [0.5, 0.02, -0.03];
        let s = bar.state(&a, &b);
        let k = bar.tangent_block(&s);
        for j in 0..3 {
            let h = 1e-7;
            let mut bp = b;
            bp[j] += h;
            let sp = bar.state(&a, &bp);
            for i in 0..3 {
                let fd = (sp.force_n * sp.n[i] - s.force_n * s.n[i]) / h;
                assert!(
                    (fd - k[i][j]).abs() < 1e-5 * k[0][0].abs(),
                    "K[{i}][{j}] {} vs {fd}",
                    k[i][j]
                );
            }
        }
    }

    #[test]
    fn dropper_is_slack_in_compression() {
        let bar = Bar {
            nodes: [0, 1],
            l0_m: 1.0,
            ea_n: 2e5,
            tension_only: true,
        };
        let s = bar.state(&[0.0; 3], &[0.0, 0.0, 0.999]);
        assert!(s.slack);
        assert_eq!(s.force_n, 0.0);
        assert_eq!(bar.tangent_block(&s), [[0.0; 3]; 3]);
        let t = bar.state(&[0.0; 3], &[0.0, 0.0, 1.001]);
        assert!(!t.slack);
        assert!((t.force_n - 200.0).abs() < 1e-9);
    }

    #[test]
    fn bending_stencil_is_exact_for_a_parabola() {
        // w = x² has curvature 2 whatever the spacing.
        let b = Bend::new([0, 1, 2], 0.3, 0.7, 1.0);
        let (x0, x1, x2) = (-0.3f64, 0.0f64, 0.7f64);
        assert!((b.curvature([x0 * x0, x1 * x1, x2 * x2]) - 2.0).abs() < 1e-12);
        assert!(b.curvature([1.0, 1.0, 1.0]).abs() < 1e-12);
    }
}
