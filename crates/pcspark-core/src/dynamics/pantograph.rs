//! Lumped-mass pantograph with any number of levels (seed paper eq. 11, M ẍ + C ẋ + K x = F).
//!
//! Masses are numbered from the collector head (0) down to the lowest frame (n−1). Spring and
//! damper i join mass i to mass i+1; the last joins the lowest mass to the roof. The uplift F
//! (static + aerodynamic) acts on the lowest mass. The degrees of freedom q are the vertical
//! displacements from the initial static configuration, in which the head presses on the wire
//! with F: there the internal springs carry the static compression F, which enters as the
//! constant preload F·(e_head − e_lowest).

use super::config::PantographConfig;

/// One pantograph of the train.
#[derive(Debug, Clone, PartialEq)]
pub struct Pantograph {
    /// Masses, kg, head first.
    pub masses_kg: Vec<f64>,
    /// Stiffnesses, N/m.
    pub stiffness_n_m: Vec<f64>,
    /// Dampings, N·s/m.
    pub damping_n_s_m: Vec<f64>,
    /// Uplift on the lowest mass, N.
    pub uplift_n: f64,
    /// Distance behind the leading pantograph, m.
    pub offset_m: f64,
    /// First global degree of freedom.
    pub first_dof: usize,
}

impl Pantograph {
    /// Pantograph from data with its total uplift, train offset and first global DOF.
    pub fn new(
        cfg: &PantographConfig,
        uplift_n: f64,
        offset_m: f64,
        first_dof: usize,
    ) -> Pantograph {
        Pantograph {
            masses_kg: cfg.masses_kg.clone(),
            stiffness_n_m: cfg.stiffness_n_m.clone(),
            damping_n_s_m: cfg.damping_n_s_m.clone(),
            uplift_n,
            offset_m,
            first_dof,
        }
    }

    /// Number of levels.
    pub fn levels(&self) -> usize {
        self.masses_kg.len()
    }

    /// Global DOF of the collector head.
    pub fn head_dof(&self) -> usize {
        self.first_dof
    }

    /// Triplets of the chain matrix with coefficients `coef` (stiffness or damping) at the
    /// pantograph's global degrees of freedom.
    pub fn chain_triplets(&self, coef: &[f64]) -> Vec<(usize, usize, f64)> {
        let n = self.levels();
        let d = self.first_dof;
        let mut t = Vec::with_capacity(4 * n);
        for (i, &k) in coef.iter().enumerate() {
            t.push((d + i, d + i, k));
            if i + 1 < n {
                t.extend([
                    (d + i + 1, d + i + 1, k),
                    (d + i, d + i + 1, -k),
                    (d + i + 1, d + i, -k),
                ]);
            }
        }
        t
    }

    /// Add the chain force coef·(relative motion) for the vector `x` into `out`.
    pub fn add_chain_force(&self, coef: &[f64], x: &[f64], out: &mut [f64]) {
        let n = self.levels();
        let d = self.first_dof;
        for (i, &k) in coef.iter().enumerate() {
            let rel = if i + 1 < n {
                x[d + i] - x[d + i + 1]
            } else {
                x[d + i]
            };
            out[d + i] += k * rel;
            if i + 1 < n {
                out[d + i + 1] -= k * rel;
            }
        }
    }

    /// Constant external load: uplift on the lowest mass plus the static spring preload.
    pub fn add_load(&self, load: &mut [f64]) {
        let n = self.levels();
        load[self.first_dof + n - 1] += self.uplift_n;
        if n > 1 {
            load[self.first_dof] += self.uplift_n;
            load[self.first_dof + n - 1] -= self.uplift_n;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn static_deflection_under_a_head_load_matches_series_springs() {
        let cfg = PantographConfig {
            masses_kg: vec![7.2, 15.0],
            stiffness_n_m: vec![4200.0, 50.0],
            damping_n_s_m: vec![10.0, 90.0],
            static_uplift_n: 120.0,
            aero_uplift_n_h2_km2: 0.0,
            working_width_m: 1.2,
        };
        let p = Pantograph::new(&cfg, 120.0, 0.0, 0);
        // A downward 1 N on the head moves it by 1/k1 + 1/k2.
        let q = [-(1.0 / 4200.0 + 1.0 / 50.0), -1.0 / 50.0];
        let mut f = [0.0; 2];
        p.add_chain_force(&p.stiffness_n_m, &q, &mut f);
        assert!((f[0] + 1.0).abs() < 1e-12 && f[1].abs() < 1e-12, "{f:?}");
        let mut load = [0.0; 2];
        p.add_load(&mut load);
        assert_eq!(load, [120.0, 0.0]);
    }
}
