//! Nonlinear statics by full Newton–Raphson (tangent rebuilt every iteration, symbolic
//! factorisation reused), and the static elasticity of the catenary: the uplift of the contact
//! wire per unit upward force at the contact point (reference notes §4.5).

use super::catenary::Catenary;
use super::sparse::{Cholesky, SymMatrix};
use super::structure::Structure;
use crate::check;
use crate::error::{Error, Result};
use crate::limits;

/// Solve f_int(u) = load + `extra_n` for the displacements u from the reference configuration.
pub fn solve(s: &Structure, extra_n: &[f64], tolerance_n: f64) -> Result<Vec<f64>> {
    let n = s.dofs();
    let mut u = vec![0.0; n];
    let mut chol: Option<Cholesky> = None;
    for _ in 0..50 {
        let mut r = s.static_residual(&u);
        for (i, ri) in r.iter_mut().enumerate() {
            if !s.fixed[i] {
                *ri -= extra_n[i];
            }
        }
        let worst = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if !worst.is_finite() {
            break;
        }
        if worst < tolerance_n {
            return Ok(u);
        }
        let k = tangent(s, &u)?;
        match chol.as_mut() {
            Some(c) => c.refactor(&k)?,
            None => chol = Some(Cholesky::new(&k)?),
        }
        let c = chol.as_mut().expect("set above");
        c.solve_in_place(&mut r);
        for (ui, di) in u.iter_mut().zip(&r) {
            *ui -= di;
        }
    }
    Err(Error::Diverged {
        time_s: 0.0,
        reason: "static Newton iteration did not converge in 50 iterations".into(),
    })
}

/// Tangent stiffness with unit diagonals on fixed degrees of freedom.
pub fn tangent(s: &Structure, u: &[f64]) -> Result<SymMatrix> {
    let mut t = s.tangent_triplets(u);
    add_fixed_diagonal(&s.fixed, &mut t);
    SymMatrix::from_triplets(s.dofs(), &t)
}

/// Unit diagonal entries on the fixed degrees of freedom, and a zero on every free diagonal so
/// the pattern always contains the full diagonal.
pub fn add_fixed_diagonal(fixed: &[bool], t: &mut Vec<(usize, usize, f64)>) {
    for (i, &f) in fixed.iter().enumerate() {
        t.push((i, i, if f { 1.0 } else { 0.0 }));
    }
}

/// Static elasticity along the contact wire in running: uplift (m) per upward force `force_n`
/// applied at each position of `x_m`, from the full nonlinear static solve (droppers may slacken).
/// `force_n` within (0, 1000] N (a pantograph's uplift), at most
/// [`limits::MAX_ELASTICITY_POSITIONS`] positions, each on the line.
pub fn elasticity_m_n(c: &Catenary, x_m: &[f64], force_n: f64) -> Result<Vec<f64>> {
    let s = &c.structure;
    check::within("force_n", force_n, f64::MIN_POSITIVE, 1000.0, "N")?;
    let max = limits::MAX_ELASTICITY_POSITIONS;
    limits::count("len(positions_m)", x_m.len() as u64, 0, max)?;
    let ends: Vec<(f64, f64)> = (0..c.contact_wires.len())
        .map(|w| c.wire_ends_m(w))
        .collect();
    let first = ends.iter().map(|e| e.0).fold(f64::INFINITY, f64::min);
    let last = ends.iter().map(|e| e.1).fold(f64::NEG_INFINITY, f64::max);
    for (i, &x) in x_m.iter().enumerate() {
        check::within(&format!("positions_m[{i}]"), x, first, last, "m")?;
    }
    let zero = vec![0.0; s.dofs()];
    x_m.iter()
        .map(|&x| {
            let wire = c.running_wire(x);
            let (_, nodes, w) = c.contact_point(wire, &zero, x);
            let mut extra = vec![0.0; s.dofs()];
            for k in 0..2 {
                extra[s.dof(nodes[k], 2)] += force_n * w[k];
            }
            let u = solve(s, &extra, 1e-6 * force_n)?;
            let (z, _, _) = c.contact_point(wire, &u, x);
            let (z0, _, _) = c.contact_point(wire, &zero, x);
            Ok((z - z0) / force_n)
        })
        .collect()
}
