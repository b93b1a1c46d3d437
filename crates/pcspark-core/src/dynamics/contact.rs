//! Penalty contact between a collector head and the contact wire at the moving contact point
//! (reference notes §3.2): P = k_s·⟨z_head − z_wire(x_p) − r(x_p)⟩₊, with z_wire interpolated by
//! the linear shape functions of the wire element under the head and P applied to its two
//! nodes with the same weights (a consistent nodal load). No penetration means no force.

/// Contact force for the penetration `penetration_m`, N (zero when the gap is open).
#[inline]
pub fn penalty_force_n(stiffness_n_m: f64, penetration_m: f64) -> f64 {
    if penetration_m > 0.0 {
        stiffness_n_m * penetration_m
    } else {
        0.0
    }
}

/// Active contact of one pantograph: the penetration δ = gᵀu + const with
/// g = e_head − w₀·e_a − w₁·e_b.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActiveContact {
    /// Head degree of freedom.
    pub head_dof: usize,
    /// Vertical degrees of freedom of the two wire nodes.
    pub wire_dofs: [usize; 2],
    /// Shape-function weights of the contact point.
    pub weights: [f64; 2],
}

/// Exact Newton treatment of the penalty contact on top of the constant factor of K_eff:
/// (K + k_s·G Gᵀ)⁻¹ r by the Sherman–Morrison–Woodbury identity,
/// x = y − Z·(I/k_s + GᵀZ)⁻¹·Gᵀy with y = K⁻¹r and Z = K⁻¹G. The columns K⁻¹e_d of the few
/// degrees of freedom under the heads are cached, so a new one is solved only when a head
/// enters a new element. The factor of K_eff is never touched.
#[derive(Debug, Default)]
pub struct ContactNewton {
    cache: Vec<(usize, Vec<f64>)>,
    capacity: usize,
    /// Scratch of [`Self::correct`] (no allocation once warm): Z's columns, the capacitance
    /// matrix and its right-hand side.
    cols: Vec<[(usize, f64); 3]>,
    s: Vec<f64>,
    rhs: Vec<f64>,
}

impl ContactNewton {
    /// A cache for `pantographs` heads (three columns each, plus slack).
    pub fn new(pantographs: usize) -> ContactNewton {
        ContactNewton {
            capacity: 4 * pantographs + 2,
            ..Default::default()
        }
    }

    /// Make sure K⁻¹e_dof is cached, most recently used last (an evicted column's storage is
    /// reused).
    fn ensure(&mut self, dof: usize, solve: &mut dyn FnMut(&mut [f64]), n: usize) {
        if let Some(k) = self.cache.iter().position(|(d, _)| *d == dof) {
            let hit = self.cache.remove(k);
            self.cache.push(hit);
            return;
        }
        let mut e = if self.cache.len() >= self.capacity {
            let mut old = self.cache.remove(0).1;
            old.fill(0.0);
            old
        } else {
            vec![0.0; n]
        };
        e[dof] = 1.0;
        solve(&mut e);
        self.cache.push((dof, e));
    }

    /// Turn `y = K⁻¹r` (in place) into (K + k_s·G Gᵀ)⁻¹ r for the active contacts.
    pub fn correct(
        &mut self,
        y: &mut [f64],
        contacts: &[ActiveContact],
        ks: f64,
        solve: &mut dyn FnMut(&mut [f64]),
    ) {
        let m = contacts.len();
        if m == 0 {
            return;
        }
        let n = y.len();
        for c in contacts {
            for d in [c.head_dof, c.wire_dofs[0], c.wire_dofs[1]] {
                self.ensure(d, solve, n);
            }
        }
        // Columns of Z = K⁻¹G as (cache index, coefficient) triples; the 3m columns just used
        // are the most recent ones and the capacity exceeds 3m, so none was evicted.
        let cache = &self.cache;
        let idx = |d: usize| {
            cache
                .iter()
                .position(|(x, _)| *x == d)
                .expect("cached above")
        };
        self.cols.clear();
        self.cols.extend(contacts.iter().map(|c| {
            [
                (idx(c.head_dof), 1.0),
                (idx(c.wire_dofs[0]), -c.weights[0]),
                (idx(c.wire_dofs[1]), -c.weights[1]),
            ]
        }));
        let cols = &self.cols;
        let gt = |c: &ActiveContact, v: &dyn Fn(usize) -> f64| {
            v(c.head_dof) - c.weights[0] * v(c.wire_dofs[0]) - c.weights[1] * v(c.wire_dofs[1])
        };
        let z = |k: usize, d: usize| {
            cols[k]
                .iter()
                .map(|&(ci, coef)| coef * cache[ci].1[d])
                .sum::<f64>()
        };
        self.s.clear();
        self.s.resize(m * m, 0.0);
        self.rhs.clear();
        self.rhs.resize(m, 0.0);
        for (j, cj) in contacts.iter().enumerate() {
            self.rhs[j] = gt(cj, &|d| y[d]);
            for k in 0..m {
                self.s[j * m + k] = gt(cj, &|d| z(k, d)) + if j == k { 1.0 / ks } else { 0.0 };
            }
        }
        solve_dense(&mut self.s, &mut self.rhs, m);
        for k in 0..m {
            let [(c0, w0), (c1, w1), (c2, w2)] = cols[k].map(|(ci, coef)| (ci, self.rhs[k] * coef));
            let (z0, z1, z2) = (&cache[c0].1, &cache[c1].1, &cache[c2].1);
            for (i, yi) in y.iter_mut().enumerate() {
                *yi -= w0 * z0[i] + w1 * z1[i] + w2 * z2[i];
            }
        }
    }
}

/// Gaussian elimination with partial pivoting of a small dense system (row-major `a`).
fn solve_dense(a: &mut [f64], b: &mut [f64], m: usize) {
    for col in 0..m {
        let p = (col..m)
            .max_by(|&i, &j| a[i * m + col].abs().total_cmp(&a[j * m + col].abs()))
            .unwrap_or(col);
        if p != col {
            for k in 0..m {
                a.swap(col * m + k, p * m + k);
            }
            b.swap(col, p);
        }
        for i in col + 1..m {
            let f = a[i * m + col] / a[col * m + col];
            for k in col..m {
                a[i * m + k] -= f * a[col * m + k];
            }
            b[i] -= f * b[col];
        }
    }
    for i in (0..m).rev() {
        let s: f64 = (i + 1..m).map(|k| a[i * m + k] * b[k]).sum();
        b[i] = (b[i] - s) / a[i * m + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_is_unilateral_and_linear() {
        assert_eq!(penalty_force_n(5e4, -1e-3), 0.0);
        assert_eq!(penalty_force_n(5e4, 0.0), 0.0);
        assert!((penalty_force_n(5e4, 2e-3) - 100.0).abs() < 1e-12);
    }

    /// The Woodbury update equals a direct solve of the updated dense matrix.
    #[test]
    fn woodbury_matches_direct_solve() {
        let k = [
            [4.0, 1.0, 0.0, 0.0],
            [1.0, 3.0, 0.5, 0.0],
            [0.0, 0.5, 2.0, 0.2],
            [0.0, 0.0, 0.2, 5.0],
        ];
        let kinv = |v: &mut [f64]| {
            let mut a: Vec<f64> = k.iter().flatten().copied().collect();
            solve_dense(&mut a, v, 4);
        };
        let c = ActiveContact {
            head_dof: 3,
            wire_dofs: [1, 2],
            weights: [0.3, 0.7],
        };
        let ks = 2.5;
        let r = [1.0, -2.0, 0.5, 3.0];
        let mut y = r;
        kinv(&mut y);
        let mut cn = ContactNewton::new(1);
        cn.correct(&mut y, &[c], ks, &mut |v| kinv(v));
        let g = [0.0, -0.3, -0.7, 1.0];
        let mut a: Vec<f64> = (0..16)
            .map(|i| k[i / 4][i % 4] + ks * g[i / 4] * g[i % 4])
            .collect();
        let mut x = r;
        solve_dense(&mut a, &mut x, 4);
        for i in 0..4 {
            assert!((x[i] - y[i]).abs() < 1e-12, "{x:?} vs {y:?}");
        }
    }
}
