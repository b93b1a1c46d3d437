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

    /// Static stiffness of the whole chain from the head to the roof (its springs in series), N/m.
    pub fn static_stiffness_n_m(&self) -> f64 {
        1.0 / self.stiffness_n_m.iter().map(|k| 1.0 / k).sum::<f64>()
    }

    /// Keep the roof's height when the head starts `dz_m` above the head of the reference
    /// configuration (the line's start, for a model of part of a line): there the chain,
    /// compressed by the uplift F at the reference, is stretched by dz and the head presses
    /// with F − k_static·dz, which becomes this pantograph's constant load.
    pub fn keep_roof_height(&mut self, dz_m: f64) {
        self.uplift_n -= self.static_stiffness_n_m() * dz_m;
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

    /// A three-level chain whose head is held dz above the reference, its frames free: the
    /// head's contact force from the chain's own balance is the kept-roof uplift F − k_static·dz.
    #[test]
    fn a_head_started_above_the_reference_presses_with_the_stretched_chain() {
        let cfg = PantographConfig {
            masses_kg: vec![6.0, 9.0, 17.0],
            stiffness_n_m: vec![7000.0, 14000.0, 80.0],
            damping_n_s_m: vec![0.0, 0.0, 70.0],
            static_uplift_n: 120.0,
            aero_uplift_n_h2_km2: 0.0,
            working_width_m: 1.2,
        };
        let reference = Pantograph::new(&cfg, 120.0, 0.0, 0);
        let dz = 0.03;
        // Frames 1, 2 in balance with the head at dz: K[1..,1..] q[1..] = load[1..] − K[1..,0] dz.
        let mut k = [[0.0; 3]; 3];
        for (i, j, v) in reference.chain_triplets(&reference.stiffness_n_m) {
            k[i][j] += v;
        }
        let mut load = [0.0; 3];
        reference.add_load(&mut load);
        let (b1, b2) = (load[1] - k[1][0] * dz, load[2] - k[2][0] * dz);
        let det = k[1][1] * k[2][2] - k[1][2] * k[2][1];
        let q = [
            dz,
            (b1 * k[2][2] - k[1][2] * b2) / det,
            (k[1][1] * b2 - k[2][1] * b1) / det,
        ];
        let contact_n = load[0] - (k[0][0] * q[0] + k[0][1] * q[1] + k[0][2] * q[2]);
        let mut kept = reference.clone();
        kept.keep_roof_height(dz);
        assert!(
            (kept.uplift_n - contact_n).abs() < 1e-9,
            "{} against {contact_n}",
            kept.uplift_n
        );
        assert!(
            contact_n < 120.0 - 2.0,
            "the roof spring pulls the head down: {contact_n}"
        );
    }
}
