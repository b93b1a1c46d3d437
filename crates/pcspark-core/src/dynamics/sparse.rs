//! Sparse symmetric matrices and their Cholesky factorisation, sequential so that results are
//! bit-identical whatever the thread count.
//!
//! The factor is built for the two triangular passes of every time step (K_eff is factorised
//! once per run and solved with about twice per step):
//! - **Decoupled DOFs** (a column holding only its diagonal: the fixed DOFs, 2/3 of all DOFs in
//!   the vertical-plane model) are solved by one multiplication each and left out of the factor.
//! - **Ordering**: reverse Cuthill–McKee on the graph of the coupled rest (no geometry). The
//!   catenary is quasi-1-D (two wires, droppers every few metres), so RCM gives a narrow profile.
//! - **Layout**: the factor L is kept in *envelope* (skyline) form: row k stores
//!   L[k, first(k)..k] contiguously, no row index at all. Cholesky fills nothing outside the
//!   envelope of A, so L is computed in place there (a bordered, row-by-row LLᵀ).
//! - **Passes**: L̃ and L̃ᵀ (in reversed numbering, so that the backward pass is a forward
//!   substitution too) are copied into fixed-width [`Band`]s, whose kernel keeps the newest
//!   unknowns in registers; nothing is allocated per call.
//!
//! Sizes and times measured on the EN 50318 K_eff, and the alternatives measured slower: see
//! [`Cholesky`].

pub use super::band::LANES;
use super::band::{Band, Unfused, check_size, dot};
use crate::error::{Error, Result};
use faer::sparse::{SparseColMat, SparseColMatRef, Triplet};

/// A square sparse matrix in compressed-column form with duplicates summed.
#[derive(Debug, Clone)]
pub struct SymMatrix {
    mat: SparseColMat<usize, f64>,
}

impl SymMatrix {
    /// Build an `n × n` matrix from (row, col, value) triplets; duplicates are summed.
    pub fn from_triplets(n: usize, triplets: &[(usize, usize, f64)]) -> Result<SymMatrix> {
        let t: Vec<Triplet<usize, usize, f64>> = triplets
            .iter()
            .map(|&(i, j, v)| Triplet::new(i, j, v))
            .collect();
        let mat = SparseColMat::try_new_from_triplets(n, n, &t).map_err(|e| Error::Config {
            path: "assembly".into(),
            message: format!("sparse matrix assembly failed: {e:?}"),
        })?;
        Ok(SymMatrix { mat })
    }

    /// y += a·A·x.
    pub fn mul_add(&self, a: f64, x: &[f64], y: &mut [f64]) {
        let m = self.mat.as_ref();
        let col_ptr = m.symbolic().col_ptr();
        let row_idx = m.symbolic().row_idx();
        let val = m.val();
        for j in 0..m.ncols() {
            let xj = a * x[j];
            for k in col_ptr[j]..col_ptr[j + 1] {
                y[row_idx[k]] += val[k] * xj;
            }
        }
    }

    /// Whether `other` has the same pattern and every value to the bit.
    pub fn same_bits(&self, other: &SymMatrix) -> bool {
        let (a, b) = (self.mat.as_ref(), other.mat.as_ref());
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
        a.nrows() == b.nrows()
            && a.symbolic().col_ptr() == b.symbolic().col_ptr()
            && a.symbolic().row_idx() == b.symbolic().row_idx()
            && bits(a.val()) == bits(b.val())
    }

    /// Number of rows (= columns).
    pub fn n(&self) -> usize {
        self.mat.nrows()
    }

    /// The faer view of the matrix (for the solve bench's baseline and for tests).
    pub fn as_faer(&self) -> SparseColMatRef<'_, usize, f64> {
        self.mat.as_ref()
    }

    /// The stored entries (row, col, value) of the lower triangle, diagonal included.
    fn lower(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        let m = self.mat.as_ref();
        let col_ptr = m.symbolic().col_ptr();
        let row_idx = m.symbolic().row_idx();
        let val = m.val();
        (0..m.ncols()).flat_map(move |j| {
            (col_ptr[j]..col_ptr[j + 1])
                .filter(move |&k| row_idx[k] >= j)
                .map(move |k| (row_idx[k], j, val[k]))
        })
    }
}

/// An LLᵀ factorisation of the lower triangle of an SPD matrix, in envelope form
/// (L = L̃·D with L̃ unit lower triangular).
///
/// The solve runs as two band passes ([`Band`], widths 12 for 3-D and 8 for the vertical
/// plane). Measured (bench `solve`, which prints these; the machine is shared, so ratios are
/// medians of interleaved batches against faer's simplicial AMD solve, the bench's baseline,
/// and ranges over five runs, which drift by ±15 %):
///
/// | K_eff | coupled DOFs | nnz(L) faer AMD | faer, RCM order | envelope (+ diagonal) | solve ratio |
/// |---|---|---|---|---|---|
/// | 2002 3-D | 14 620 of 14 648 | 164 724 | 160 167 | 147 043 | 1.76–2.1 |
/// | 2018 3-D | 26 361 of 26 409 | 297 429 | 289 725 | 265 382 | 1.67–1.9 |
/// | 2002 vertical plane | 4 880 of 14 648 | 33 913 | 34 195 | 19 745 | 2.1–2.9 |
///
/// The envelope holds fewer entries than AMD's pattern and needs no row index (8 bytes an
/// entry against 16). Measured and slower than these passes: blocks of 12 rows solved as
/// w_q = L_qq⁻¹·(b_q − M_q·w_{q−1}) with dense blocks (two short dependency chains per 12
/// rows, but 24 stored entries a row: ratio 1.15, memory-bound; 1.6 with the blocks rounded to
/// f32); the band in f32 (no gain beyond noise, so not worth the rounding); a band with 2, 4 or
/// 6 register rows (8 won on 3-D); passes over the envelope rows (ratio 1.7–2.15), among them
/// two interleaved chains A/B cut at an RCM level (the second chain's profile grows, ratio
/// 1.3); a second, column-wise copy of L̃ so that the backward pass is dot products as well
/// (2.4 on the vertical plane but 1.35 on 3-D, where the two copies overflow L2); a uniform
/// band of the widest row (263 k entries, slower); rows padded to even starts for aligned pairs
/// (no measurable change); the backward pass by groups of four rows (ratio 1.5: the in-group
/// triangle and the four-way sweep cost more than the waits they save; pairs won); pairs that
/// keep their contributions to the next pair in registers (1.3: more branches per pair).
#[derive(Clone)]
pub struct Cholesky {
    n: usize,
    /// Decoupled DOFs (only their diagonal is stored) and the inverse of that diagonal.
    decoupled: Vec<u32>,
    decoupled_inv: Vec<f64>,
    /// The decoupled DOFs whose diagonal is not exactly 1 and their inverse diagonals: a unit
    /// row leaves b as it is.
    scaled: Vec<(u32, f64)>,
    /// Position in the elimination order of each DOF (`u32::MAX` for decoupled ones).
    position: Vec<u32>,
    /// The coupled DOFs in elimination order.
    order: Vec<u32>,
    /// First column of each row's envelope, in elimination numbering.
    first: Vec<u32>,
    /// Row k of L̃ (below its unit diagonal) is `values[start[k]..start[k + 1]]`.
    start: Vec<usize>,
    values: Vec<f64>,
    /// Diagonal D of L = L̃·D (`values` holds the unit lower triangle L̃) and 1/D².
    diag: Vec<f64>,
    inv_pivot: Vec<f64>,
    /// The two passes: L̃ (forward), and L̃ᵀ in reversed numbering (row m−1−c holds column c
    /// of L̃ from the bottom up), so that the backward pass is a forward substitution too.
    forward: Band,
    backward: Band,
    /// The solve's three moves between b and the passes' unknowns (positions past the passes'
    /// zero headers; a segment's padding rows take anything and give nothing): the DOF of b at
    /// each position of the forward unknowns; the position of the forward unknown and the
    /// pivot's inverse at each position of the backward unknowns (0 at padding); and every
    /// coupled DOF with its position in the backward unknowns.
    gather: Vec<u32>,
    middle: Vec<(u32, f64)>,
    scatter: Vec<(u32, u32)>,
}

impl Cholesky {
    /// Ordering, envelope and numeric factorisation of the lower triangle of `a`.
    pub fn new(a: &SymMatrix) -> Result<Cholesky> {
        let n = a.n();
        let adjacency = Adjacency::of(a);
        let order = reverse_cuthill_mckee(&adjacency);
        let mut position = vec![u32::MAX; n];
        for (k, &i) in order.iter().enumerate() {
            position[i as usize] = k as u32;
        }
        let first = envelope_first(&adjacency, &order, &position);
        let mut start = Vec::with_capacity(order.len() + 1);
        start.push(0usize);
        for (k, &f) in first.iter().enumerate() {
            let len = start[k] + k - f as usize;
            check_size(len, n)?;
            start.push(len);
        }
        let decoupled: Vec<u32> = (0..n as u32)
            .filter(|&i| position[i as usize] == u32::MAX)
            .collect();
        let m = order.len();
        let mut chol = Cholesky {
            n,
            decoupled_inv: vec![0.0; decoupled.len()],
            decoupled,
            scaled: Vec::new(),
            position,
            order,
            first,
            values: vec![0.0; start[m]],
            start,
            diag: vec![0.0; m],
            inv_pivot: vec![0.0; m],
            forward: Band::new(&[], |_, _| 0.0)?,
            backward: Band::new(&[], |_, _| 0.0)?,
            gather: Vec::new(),
            middle: Vec::new(),
            scatter: Vec::new(),
        };
        chol.refactor(a)?;
        Ok(chol)
    }

    /// Numeric refactorisation of a matrix with the same pattern (ordering and envelope reused;
    /// a matrix whose pattern does not fit them is factorised anew).
    pub fn refactor(&mut self, a: &SymMatrix) -> Result<()> {
        if !self.load(a) {
            *self = Cholesky::new(a)?;
            return Ok(());
        }
        self.factorise()?;
        for (&i, inv) in self.decoupled.iter().zip(self.decoupled_inv.iter_mut()) {
            let d = *inv;
            if !(d > 0.0 && d.is_finite()) {
                return Err(not_spd(i as usize, d));
            }
            *inv = 1.0 / d;
        }
        self.scaled.clear();
        let pairs = self.decoupled.iter().zip(&self.decoupled_inv);
        self.scaled
            .extend(pairs.filter(|p| *p.1 != 1.0).map(|(&i, &inv)| (i, inv)));
        Ok(())
    }

    /// Scatter the lower triangle of `a` into the envelope (diagonals into `diag` and
    /// `decoupled_inv`); `false` when `a` does not fit the ordering and envelope.
    fn load(&mut self, a: &SymMatrix) -> bool {
        if a.n() != self.n {
            return false;
        }
        self.values.fill(0.0);
        self.diag.fill(0.0);
        self.decoupled_inv.fill(0.0);
        for (r, c, v) in a.lower() {
            let (pr, pc) = (self.position[r], self.position[c]);
            if r == c {
                match pr {
                    u32::MAX => {
                        let d = self.decoupled.binary_search(&(r as u32));
                        self.decoupled_inv[d.unwrap_or_default()] = v;
                    }
                    p => self.diag[p as usize] = v,
                }
                continue;
            }
            if pr == u32::MAX || pc == u32::MAX {
                return false;
            }
            let (hi, lo) = (pr.max(pc) as usize, pr.min(pc));
            if lo < self.first[hi] {
                return false;
            }
            self.values[self.start[hi] + (lo - self.first[hi]) as usize] = v;
        }
        true
    }

    /// Bordered LLᵀ in the envelope, row by row: L[i,j] = (A[i,j] − L[i,·]·L[j,·]) / L[j,j],
    /// L[i,i] = √(A[i,i] − L[i,·]·L[i,·]).
    fn factorise(&mut self) -> Result<()> {
        for i in 0..self.order.len() {
            let fi = self.first[i] as usize;
            let (done, rest) = self.values.split_at_mut(self.start[i]);
            let row_i = &mut rest[..i - fi];
            for j in fi..i {
                let fj = self.first[j] as usize;
                let lo = fi.max(fj);
                let row_j = &done[self.start[j]..self.start[j + 1]];
                let s =
                    row_i[j - fi] - dot::<Unfused, f64>(&row_i[lo - fi..j - fi], &row_j[lo - fj..]);
                row_i[j - fi] = s / self.diag[j];
            }
            let d = self.diag[i] - dot::<Unfused, f64>(row_i, row_i);
            if !(d > 0.0 && d.is_finite()) {
                return Err(not_spd(self.order[i] as usize, d));
            }
            self.diag[i] = d.sqrt();
        }
        self.split_diagonal();
        self.passes()
    }

    /// The two passes' [`Band`]s of L̃ and L̃ᵀ. Column c of L̃ spans rows c+1..=last(c), the
    /// last row whose envelope reaches c.
    fn passes(&mut self) -> Result<()> {
        let m = self.order.len();
        let (first, start, values) = (&self.first, &self.start, &self.values);
        let entry = |i: usize, c: usize| {
            let fi = first[i] as usize;
            if fi <= c {
                values[start[i] + c - fi]
            } else {
                0.0
            }
        };
        self.forward = Band::new(first, entry)?;
        let mut last: Vec<usize> = (0..m).collect();
        for i in 0..m {
            for l in &mut last[first[i] as usize..i] {
                *l = i;
            }
        }
        let back_first: Vec<u32> = (0..m)
            .map(|kb| (kb - (last[m - 1 - kb] - (m - 1 - kb))) as u32)
            .collect();
        self.backward = Band::new(&back_first, |kb, jb| entry(m - 1 - jb, m - 1 - kb))?;
        self.moves();
        Ok(())
    }

    /// The solve's moves between b and the passes' unknowns (see the fields).
    fn moves(&mut self) {
        let m = self.order.len();
        let head = self.forward.header_len();
        let (y, y_slot) = self.forward.unknowns();
        self.gather = vec![0; y.len() - head];
        for (&s, &i) in y_slot.iter().zip(&self.order) {
            self.gather[s as usize - head] = i;
        }
        let head = self.backward.header_len();
        let (z, z_slot) = self.backward.unknowns();
        self.middle = vec![(0, 0.0); z.len() - head];
        for (k, &s) in z_slot.iter().enumerate() {
            self.middle[s as usize - head] = (y_slot[m - 1 - k], self.inv_pivot[m - 1 - k]);
        }
        self.scatter = (self.order.iter().rev().zip(z_slot))
            .map(|(&i, &s)| (i, s))
            .collect();
    }

    /// L = L̃·D: divide each column by its diagonal, keep 1/D² (the pivots' inverses).
    fn split_diagonal(&mut self) {
        for k in 0..self.order.len() {
            let f = self.first[k] as usize;
            let row = &mut self.values[self.start[k]..self.start[k + 1]];
            for (l, d) in row.iter_mut().zip(&self.diag[f..k]) {
                *l /= d;
            }
        }
        for (inv, d) in self.inv_pivot.iter_mut().zip(&self.diag) {
            *inv = 1.0 / (d * d);
        }
    }

    /// Segments of rows that each pass substitutes side by side (1, or 4 for a triangle that
    /// stays in cache: see [`super::band`]).
    pub fn segments(&self) -> usize {
        self.forward.segments().max(self.backward.segments())
    }

    /// Solve A·x = b in place: L̃·w = b (forward), z = D⁻²·w, L̃ᵀ·x = z (backward), both
    /// passes by [`Band::substitute`] (see there for the kernel and for the fused
    /// multiply-adds' effect on the last bits).
    pub fn solve_in_place(&mut self, b: &mut [f64]) {
        self.scale_decoupled(b);
        let head = self.forward.header_len();
        let (y, _) = self.forward.unknowns();
        for (yk, &i) in y[head..].iter_mut().zip(&self.gather) {
            *yk = b[i as usize];
        }
        self.forward.substitute();
        let head = self.backward.header_len();
        let (y, _) = self.forward.unknowns();
        let (z, _) = self.backward.unknowns();
        for (zk, &(s, p)) in z[head..].iter_mut().zip(&self.middle) {
            *zk = y[s as usize] * p;
        }
        self.backward.substitute();
        let (x, _) = self.backward.unknowns();
        for &(i, s) in &self.scatter {
            b[i as usize] = x[s as usize];
        }
    }

    /// [`Self::solve_in_place`] of [`LANES`] right-hand sides at once, one pass over the
    /// factor for all (about the cost of one solve): each result is bit-identical to its solve
    /// alone.
    pub fn solve_lanes_in_place(&mut self, b: [&mut [f64]; LANES]) {
        let mut b = b;
        for x in b.iter_mut() {
            self.scale_decoupled(x);
        }
        let m = self.order.len();
        let (y, slot) = self.forward.lane_unknowns();
        for (&s, &i) in slot.iter().zip(&self.order) {
            y[s as usize] = std::array::from_fn(|r| b[r][i as usize]);
        }
        self.forward.substitute_lanes();
        let (y, y_slot) = self.forward.lane_unknowns();
        let (z, z_slot) = self.backward.lane_unknowns();
        for (k, &s) in z_slot.iter().enumerate() {
            let p = self.inv_pivot[m - 1 - k];
            z[s as usize] = y[y_slot[m - 1 - k] as usize].map(|v| v * p);
        }
        self.backward.substitute_lanes();
        let (x, slot) = self.backward.lane_unknowns();
        for (&i, &s) in self.order.iter().rev().zip(slot) {
            for (br, &xr) in b.iter_mut().zip(&x[s as usize]) {
                br[i as usize] = xr;
            }
        }
    }

    /// The decoupled DOFs of `b` divided by their diagonal (the rest of the solve leaves them).
    fn scale_decoupled(&self, b: &mut [f64]) {
        assert_eq!(b.len(), self.n, "right-hand side of the wrong length");
        for &(i, inv) in &self.scaled {
            b[i as usize] *= inv;
        }
    }

    /// Number of coupled DOFs (those in the factor).
    pub fn coupled(&self) -> usize {
        self.order.len()
    }

    /// The coupled DOFs in elimination order (the solve bench compares orderings with it).
    pub fn elimination_order(&self) -> &[u32] {
        &self.order
    }

    /// Stored entries of L below the diagonal (the envelope).
    pub fn envelope_len(&self) -> usize {
        self.values.len()
    }
}

impl std::fmt::Debug for Cholesky {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Cholesky")
            .field("n", &self.n)
            .field("coupled", &self.order.len())
            .field("envelope", &self.values.len())
            .finish()
    }
}

fn not_spd(dof: usize, pivot: f64) -> Error {
    Error::Diverged {
        time_s: 0.0,
        reason: format!(
            "matrix is not positive definite: pivot {pivot:e} at degree of freedom {dof}"
        ),
    }
}

/// The off-diagonal graph of the lower triangle, symmetrised (compressed rows).
struct Adjacency {
    start: Vec<usize>,
    neighbours: Vec<u32>,
}

impl Adjacency {
    fn of(a: &SymMatrix) -> Adjacency {
        let n = a.n();
        let mut degree = vec![0usize; n + 1];
        for (r, c, _) in a.lower().filter(|&(r, c, _)| r != c) {
            degree[r + 1] += 1;
            degree[c + 1] += 1;
        }
        for i in 0..n {
            degree[i + 1] += degree[i];
        }
        let start = degree;
        let mut fill = start.clone();
        let mut neighbours = vec![0u32; start[n]];
        for (r, c, _) in a.lower().filter(|&(r, c, _)| r != c) {
            neighbours[fill[r]] = c as u32;
            fill[r] += 1;
            neighbours[fill[c]] = r as u32;
            fill[c] += 1;
        }
        Adjacency { start, neighbours }
    }

    fn of_node(&self, i: usize) -> &[u32] {
        &self.neighbours[self.start[i]..self.start[i + 1]]
    }

    fn degree(&self, i: usize) -> usize {
        self.start[i + 1] - self.start[i]
    }
}

/// Reverse Cuthill–McKee order of the nodes that have neighbours, component by component, each
/// from a pseudo-peripheral node (George & Liu): breadth-first levels, neighbours by ascending
/// degree, then reversed.
fn reverse_cuthill_mckee(g: &Adjacency) -> Vec<u32> {
    let n = g.start.len() - 1;
    let mut seen = vec![false; n];
    let mut order = Vec::new();
    let mut scratch = Vec::new();
    for s in 0..n {
        if seen[s] || g.degree(s) == 0 {
            continue;
        }
        let root = peripheral(g, s, &mut scratch);
        let begin = order.len();
        seen[root] = true;
        order.push(root as u32);
        let mut head = begin;
        while head < order.len() {
            let v = order[head] as usize;
            head += 1;
            let from = order.len();
            for &w in g.of_node(v) {
                if !seen[w as usize] {
                    seen[w as usize] = true;
                    order.push(w);
                }
            }
            order[from..].sort_by_key(|&w| (g.degree(w as usize), w));
        }
        order[begin..].reverse();
    }
    order
}

/// A pseudo-peripheral node of the component of `s`: repeat a breadth-first search from a node
/// of least degree in the last level while the eccentricity grows.
fn peripheral(g: &Adjacency, s: usize, levels: &mut Vec<u32>) -> usize {
    let mut root = s;
    let mut ecc = bfs_last_level(g, root, levels);
    loop {
        let cand = levels
            .iter()
            .map(|&w| w as usize)
            .min_by_key(|&w| (g.degree(w), w))
            .unwrap_or(root);
        let e = bfs_last_level(g, cand, levels);
        if e <= ecc {
            return root;
        }
        (root, ecc) = (cand, e);
    }
}

/// Breadth-first search from `root`: its eccentricity, and the last level left in `last`.
fn bfs_last_level(g: &Adjacency, root: usize, last: &mut Vec<u32>) -> usize {
    let mut depth = vec![u32::MAX; g.start.len() - 1];
    depth[root] = 0;
    let mut queue = vec![root as u32];
    let mut head = 0;
    while head < queue.len() {
        let v = queue[head] as usize;
        head += 1;
        for &w in g.of_node(v) {
            if depth[w as usize] == u32::MAX {
                depth[w as usize] = depth[v] + 1;
                queue.push(w);
            }
        }
    }
    let ecc = depth[*queue.last().unwrap_or(&(root as u32)) as usize];
    last.clear();
    last.extend(queue.iter().copied().filter(|&w| depth[w as usize] == ecc));
    ecc as usize
}

/// First column of each row's envelope, in elimination numbering: the smallest position among
/// the row's neighbours before it, at most k − 2: rows of at least two entries (a zero or two
/// in a few rows) keep the passes on one branch.
fn envelope_first(g: &Adjacency, order: &[u32], position: &[u32]) -> Vec<u32> {
    order
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            g.of_node(i as usize)
                .iter()
                .map(|&w| position[w as usize])
                .fold(k as u32, u32::min)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::{Config, Model};
    use faer::prelude::Solve;
    use faer::{Mat, Side};
    use proptest::prelude::*;

    /// ‖A·x − b‖ / ‖b‖.
    fn relative_residual(a: &SymMatrix, x: &[f64], b: &[f64]) -> f64 {
        let mut r: Vec<f64> = b.iter().map(|v| -v).collect();
        a.mul_add(1.0, x, &mut r);
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        norm(&r) / norm(b).max(f64::MIN_POSITIVE)
    }

    /// The solution by faer's dense LLᵀ (an independent reference).
    fn dense_solve(a: &SymMatrix, b: &[f64]) -> Vec<f64> {
        let n = a.n();
        let dense = a.as_faer().to_dense();
        let rhs = Mat::from_fn(n, 1, |i, _| b[i]);
        let x = dense.llt(Side::Lower).expect("SPD").solve(&rhs);
        (0..n).map(|i| x[(i, 0)]).collect()
    }

    /// x from the envelope solve, checked against the residual and the dense reference.
    fn check_solve(a: &SymMatrix, b: &[f64]) {
        let mut x = b.to_vec();
        Cholesky::new(a).unwrap().solve_in_place(&mut x);
        let residual = relative_residual(a, &x, b);
        assert!(residual <= 1e-12, "residual {residual:e}");
        let reference = dense_solve(a, b);
        let scale = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (u, v) in x.iter().zip(&reference) {
            assert!((u - v).abs() <= 1e-10 * scale, "{u} vs dense {v}");
        }
    }

    /// Symmetric triplets (both triangles) of a diagonally dominant matrix: a band of
    /// half-width `band`, `couplings` (i, j, value) between arbitrary rows, `decoupled` rows
    /// with only their diagonal.
    fn spd(
        n: usize,
        band: usize,
        couplings: &[(usize, usize, f64)],
        decoupled: &[usize],
    ) -> SymMatrix {
        let is_free = |i: usize| !decoupled.contains(&i);
        let mut t = Vec::new();
        let mut off = vec![0.0; n];
        let mut couple = |i: usize, j: usize, v: f64| {
            if i != j && is_free(i) && is_free(j) {
                t.push((i, j, v));
                t.push((j, i, v));
                off[i] += v.abs();
                off[j] += v.abs();
            }
        };
        for i in 0..n {
            for j in i + 1..(i + band + 1).min(n) {
                couple(i, j, ((i * 7 + j * 3) % 11) as f64 - 5.0);
            }
        }
        for &(i, j, v) in couplings {
            couple(i % n, j % n, v);
        }
        t.extend((0..n).map(|i| (i, i, off[i] + 1.0 + (i % 5) as f64)));
        SymMatrix::from_triplets(n, &t).unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn random_spd_solves_agree_with_the_dense_reference(
            n in 1usize..60,
            band in 0usize..6,
            couplings in prop::collection::vec((0usize..60, 0usize..60, -3.0f64..3.0), 0..12),
            decoupled in prop::collection::vec(0usize..60, 0..15),
            seed in 0u64..1000,
        ) {
            let a = spd(n, band, &couplings, &decoupled);
            let b: Vec<f64> = (0..n).map(|i| ((i as u64 * 31 + seed) as f64).sin()).collect();
            check_solve(&a, &b);
            // Four right-hand sides solved side by side give, bit for bit, their solves alone.
            let mut chol = Cholesky::new(&a).unwrap();
            let mut lanes: Vec<Vec<f64>> = (0..LANES as u64)
                .map(|r| (0..n).map(|i| ((i as u64 * 31 + seed + 7 * r) as f64).sin()).collect())
                .collect();
            let singles: Vec<Vec<f64>> = lanes
                .iter()
                .map(|b| {
                    let mut x = b.clone();
                    chol.solve_in_place(&mut x);
                    x
                })
                .collect();
            let [l0, l1, l2, l3] = &mut lanes[..] else { unreachable!() };
            chol.solve_lanes_in_place([l0, l1, l2, l3]);
            for (got, want) in lanes.iter().zip(&singles) {
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                prop_assert_eq!(bits(got), bits(want));
            }
        }
    }

    /// The real K_eff of a coarse 5-span catenary (3-D and vertical plane): the solve leaves a
    /// residual at rounding level and agrees with the dense reference.
    #[test]
    fn catenary_k_eff_solves_to_rounding() {
        let text = include_str!("../../../../python/pcspark/data/en50318_2002.toml");
        for vertical_plane in [false, true] {
            let mut c = Config::from_toml(text).unwrap();
            c.catenary.spans = Some(5);
            c.simulation.element_length_m = 1.0;
            c.simulation.evaluation_first_span = 2;
            c.simulation.evaluation_spans = 1;
            c.simulation.vertical_plane = vertical_plane;
            let model = Model::new(&c, 300.0 / 3.6).unwrap();
            let a = model.k_eff();
            let chol = Cholesky::new(a).unwrap();
            assert!(
                chol.coupled() < a.n(),
                "fixed DOFs are left out of the factor"
            );
            let b: Vec<f64> = (0..a.n()).map(|i| (i as f64 * 0.37).cos() * 1e3).collect();
            check_solve(a, &b);
        }
    }

    #[test]
    fn empty_and_diagonal_matrices() {
        let empty = SymMatrix::from_triplets(0, &[]).unwrap();
        Cholesky::new(&empty).unwrap().solve_in_place(&mut []);
        let d = SymMatrix::from_triplets(3, &[(0, 0, 2.0), (1, 1, 4.0), (2, 2, 0.5)]).unwrap();
        let mut chol = Cholesky::new(&d).unwrap();
        assert_eq!(chol.coupled(), 0);
        let mut x = [2.0, 2.0, 2.0];
        chol.solve_in_place(&mut x);
        assert_eq!(x, [1.0, 0.5, 4.0]);
        let mut zero = [0.0; 3];
        chol.solve_in_place(&mut zero);
        assert_eq!(zero, [0.0; 3]);
    }

    #[test]
    fn a_matrix_not_positive_definite_is_a_diverged_error() {
        // Coupled: [[1, 2], [2, 1]] has eigenvalues 3 and −1.
        let indefinite = [
            (0, 0, 1.0),
            (1, 1, 1.0),
            (0, 1, 2.0),
            (1, 0, 2.0),
            (2, 2, 1.0),
        ];
        // Decoupled: a zero diagonal (also a missing one).
        let singular = [(0, 0, 1.0), (2, 2, 0.0)];
        for t in [&indefinite[..], &singular[..]] {
            let a = SymMatrix::from_triplets(3, t).unwrap();
            let e = Cholesky::new(&a).unwrap_err();
            assert!(
                matches!(&e, Error::Diverged { reason, .. } if reason.contains("positive definite")),
                "{e}"
            );
        }
    }

    #[test]
    fn refactor_reuses_the_pattern_and_rebuilds_for_a_new_one() {
        let a = spd(30, 3, &[(0, 29, 1.0)], &[4, 17]);
        let mut chol = Cholesky::new(&a).unwrap();
        let b: Vec<f64> = (0..30).map(|i| i as f64 - 10.0).collect();
        let scaled = SymMatrix::from_triplets(
            30,
            &a.lower()
                .flat_map(|(r, c, v)| [(r, c, 2.0 * v), (c, r, 2.0 * v)])
                .filter(|&(r, c, _)| r != c)
                .chain(
                    a.lower()
                        .filter(|&(r, c, _)| r == c)
                        .map(|(r, c, v)| (r, c, 2.0 * v)),
                )
                .collect::<Vec<_>>(),
        )
        .unwrap();
        for m in [&scaled, &spd(30, 5, &[(3, 21, 2.0)], &[])] {
            chol.refactor(m).unwrap();
            let mut x = b.clone();
            chol.solve_in_place(&mut x);
            assert!(relative_residual(m, &x, &b) <= 1e-12);
        }
    }
}
