//! Quasi-steady buffeting of the contact and messenger wire (Song et al., VSD 2016):
//! per unit length
//!
//!   F = ½ ρ D |V_r| (C_D(α) V_r + C_L(α) V_r⊥),  V_r = V_wind − V_wire,  α = atan2(V_r,z, V_r,y),
//!
//! in the lateral–vertical plane (the along-track component of the flow does not load a wire
//! along x), V_r⊥ the relative flow turned by +90°. V_wind = (U + r(t)·u) e_a + r(t)·w e_n with
//! e_a = (cos θ_A, sin θ_A) the mean wind direction, e_n = (−sin θ_A, cos θ_A), u and w the
//! turbulent field at the node and r(t) the fade-in ramp. Because the wire velocity is in V_r,
//! the aerodynamic damping is in the model: for C_L = 0 and constant C_D its linearisation is
//! ρ U D C_D per unit length along the wind and ½ ρ U D C_D across it. Each node carries the
//! load of half of each adjacent element (the lumping of the wire masses).

use super::catenary::Catenary;
use super::config::Config;
use super::structure::Structure;
use super::wind_config::{Turbulence, WindConfig, WireAeroConfig};
use crate::error::Result;
use crate::wind::grid::{GridField, GridPoint};

/// A coefficient over the angle of attack, linear between rows, constant beyond the ends.
#[derive(Debug, Clone, PartialEq)]
struct Table {
    angle_rad: Vec<f64>,
    value: Vec<f64>,
}

impl Table {
    fn new(rows: &[[f64; 2]]) -> Table {
        Table {
            angle_rad: rows.iter().map(|r| r[0].to_radians()).collect(),
            value: rows.iter().map(|r| r[1]).collect(),
        }
    }

    fn constant(&self) -> bool {
        self.value.len() == 1
    }

    fn at(&self, alpha_rad: f64) -> f64 {
        let k = self.angle_rad.partition_point(|&a| a <= alpha_rad);
        if k == 0 {
            return self.value[0];
        }
        if k == self.value.len() {
            return self.value[k - 1];
        }
        let (a0, a1) = (self.angle_rad[k - 1], self.angle_rad[k]);
        let t = (alpha_rad - a0) / (a1 - a0);
        self.value[k - 1] + t * (self.value[k] - self.value[k - 1])
    }
}

/// One wire's aerodynamics.
#[derive(Debug, Clone, PartialEq)]
struct Wire {
    /// ½ρD, kg/m².
    half_rho_d: f64,
    drag: Table,
    lift: Table,
}

impl Wire {
    /// Force per unit length (lateral, vertical) for the relative flow `(vy, vz)`, N/m.
    #[inline]
    fn force_n_m(&self, vy: f64, vz: f64) -> (f64, f64) {
        let speed = (vy * vy + vz * vz).sqrt();
        let (cd, cl) = if self.drag.constant() && self.lift.constant() {
            (self.drag.value[0], self.lift.value[0])
        } else {
            let alpha = vz.atan2(vy);
            (self.drag.at(alpha), self.lift.at(alpha))
        };
        let q = self.half_rho_d * speed;
        (q * (cd * vy - cl * vz), q * (cd * vz + cl * vy))
    }
}

/// A loaded wire node.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Node {
    /// The node's lateral and vertical degrees of freedom.
    dofs: [usize; 2],
    wire: usize,
    length_m: f64,
    grid: GridPoint,
}

/// Where a model lies in its line's turbulent field. A line has one field, a function of the
/// seed, the position along the line and the line's time (from its first support, over the
/// whole line's run); a model of part of it (a travelling window) takes the part it spans, so
/// that every window samples its own stretch and time of the same field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldFrame {
    /// Along-track position of the field's first point: the line's first support, m.
    pub origin_m: f64,
    /// Length of the line, m.
    pub length_m: f64,
    /// Duration of the whole line's run, s.
    pub duration_s: f64,
    /// The line's time at the model's t = 0, s.
    pub offset_s: f64,
}

impl FieldFrame {
    /// The frame of a model that is the whole line of `config`, run at `speed_m_s`.
    pub fn of_line(config: &Config, speed_m_s: f64) -> FieldFrame {
        let g = config.line_geometry();
        FieldFrame {
            origin_m: g.start_m(),
            length_m: g.length_m(),
            duration_s: config.run_duration_s(speed_m_s),
            offset_s: 0.0,
        }
    }
}

/// What a run reports of its wind: the mean speed at the wires and the grid of the line's
/// turbulent field (the whole line's, for one model as for a windowed run).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindSummary {
    /// Mean wind speed U at the wires, m/s.
    pub speed_at_wires_m_s: f64,
    /// The line's field grid (`None` for steady wind).
    pub field: Option<FieldGrid>,
}

/// The grid the line's turbulent field is tabulated on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldGrid {
    /// Number of points along the line.
    pub points: usize,
    /// Spacing of the points, m.
    pub spacing_m: f64,
    /// Time step of the tabulated series, s.
    pub dt_s: f64,
    /// Frequency-line spacing, Hz.
    pub frequency_step_hz: f64,
}

impl WindSummary {
    /// The wind on the line of `config` run at `speed_m_s`; `None` in calm air.
    pub fn of_line(config: &Config, speed_m_s: f64) -> Option<WindSummary> {
        let wind = config.wind.as_ref().filter(|w| w.active())?;
        let field = match wind.turbulence {
            Turbulence::None => None,
            Turbulence::Kaimal => {
                let frame = FieldFrame::of_line(config, speed_m_s);
                let s = wind.sampling_for(frame.length_m, frame.duration_s);
                Some(FieldGrid {
                    points: s.points(),
                    spacing_m: s.used_spacing_m(),
                    dt_s: s.dt_s,
                    frequency_step_hz: s.used_frequency_step_hz(),
                })
            }
        };
        Some(WindSummary {
            speed_at_wires_m_s: wind.conditions().mean_speed_m_s,
            field,
        })
    }
}

/// The wind load on the wires of a structure.
#[derive(Debug, Clone, PartialEq)]
pub struct AeroLoad {
    nodes: Vec<Node>,
    wires: Vec<Wire>,
    /// Mean wind speed U at the wires, m/s.
    pub speed_m_s: f64,
    along: [f64; 2],
    normal: [f64; 2],
    ramp_s: f64,
    /// The line's time at the model's t = 0 ([`FieldFrame::offset_s`]), s.
    offset_s: f64,
    /// The part of the line's turbulent field the model spans (`None` for steady wind).
    pub field: Option<GridField>,
}

impl AeroLoad {
    /// The load of `config` on the wires `(nodes in along-track order, data)` of `s`, a model
    /// placed by `frame` in its line's field and run for `duration_s`; `None` when the wind is
    /// off (speed 0).
    pub fn new(
        s: &Structure,
        wires: &[(&[usize], &WireAeroConfig)],
        config: &WindConfig,
        frame: &FieldFrame,
        duration_s: f64,
    ) -> Result<Option<AeroLoad>> {
        if !config.active() {
            return Ok(None);
        }
        let conditions = config.conditions();
        let field = match config.turbulence {
            Turbulence::None => None,
            Turbulence::Kaimal => {
                let line = config.sampling_for(frame.length_m, frame.duration_s);
                let xs = wires
                    .iter()
                    .flat_map(|(n, _)| n.iter().map(|&i| s.coords[i][0]));
                let (a, b) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                    (a.min(x), b.max(x))
                });
                let t = (frame.offset_s, frame.offset_s + duration_s);
                let part = line.part((a - frame.origin_m, b - frame.origin_m), t);
                Some(GridField::generate_part(&conditions, &line, &part)?)
            }
        };
        let mut nodes = Vec::new();
        for (w, (wire_nodes, _)) in wires.iter().enumerate() {
            for (k, &node) in wire_nodes.iter().enumerate() {
                let x = |i: usize| s.coords[wire_nodes[i]][0];
                let left = if k > 0 { x(k) - x(k - 1) } else { 0.0 };
                let right = if k + 1 < wire_nodes.len() {
                    x(k + 1) - x(k)
                } else {
                    0.0
                };
                let grid = field.as_ref().map_or(
                    GridPoint {
                        index: 0,
                        weight: 0.0,
                    },
                    |f| f.locate(x(k) - frame.origin_m),
                );
                nodes.push(Node {
                    dofs: [s.dof(node, 1), s.dof(node, 2)],
                    wire: w,
                    length_m: 0.5 * (left + right),
                    grid,
                });
            }
        }
        let (sin, cos) = conditions.attack_angle_rad.sin_cos();
        Ok(Some(AeroLoad {
            nodes,
            wires: wires
                .iter()
                .map(|(_, a)| Wire {
                    half_rho_d: 0.5 * config.air_density_kg_m3 * a.diameter_m,
                    drag: Table::new(&a.drag_coefficients),
                    lift: Table::new(&a.lift_coefficients),
                })
                .collect(),
            speed_m_s: conditions.mean_speed_m_s,
            along: [cos, sin],
            normal: [-sin, cos],
            // Only the line's start fades the gusts in; a window starts in them.
            ramp_s: if frame.offset_s > 0.0 {
                0.0
            } else {
                config.fluctuation_ramp_s
            },
            offset_s: frame.offset_s,
            field,
        }))
    }

    /// The load on every contact and messenger wire of a catenary (every tension section of a
    /// line, the same field at the same position).
    pub fn for_catenary(
        c: &Catenary,
        config: &WindConfig,
        frame: &FieldFrame,
        duration_s: f64,
    ) -> Result<Option<AeroLoad>> {
        let contact = c
            .contact_wires
            .iter()
            .map(|w| (&w[..], &config.contact_wire));
        let messenger = c
            .messenger_wires
            .iter()
            .map(|w| (&w[..], &config.messenger_wire));
        let wires: Vec<_> = contact.chain(messenger).collect();
        AeroLoad::new(&c.structure, &wires, config, frame, duration_s)
    }

    /// Fade-in factor of the fluctuations at the model's time `t_s` (1 throughout for a window
    /// after the line's start, which starts in the gusts).
    fn ramp(&self, t_s: f64) -> f64 {
        if t_s >= self.ramp_s {
            1.0
        } else {
            0.5 * (1.0 - (std::f64::consts::PI * t_s / self.ramp_s).cos())
        }
    }

    /// Add `scale` × the nodal wind forces at time `t_s` for the nodal velocities `v` into `out`
    /// (`v = None`: wire at rest). `turbulent = false` gives the mean-wind load.
    pub fn add_forces(
        &self,
        v: Option<&[f64]>,
        t_s: f64,
        turbulent: bool,
        scale: f64,
        out: &mut [f64],
    ) {
        // The gust (u, w) of every grid point at t_s, turned into (lateral, vertical) and
        // faded in, once per call; each node then interpolates between two points.
        let r = self.ramp(t_s);
        let gusts: Option<Vec<(f64, f64)>> = self.field.as_ref().filter(|_| turbulent).map(|f| {
            f.at_time(f.time_weight(t_s + self.offset_s))
                .into_iter()
                .map(|(u, w)| {
                    (
                        r * (u * self.along[0] + w * self.normal[0]),
                        r * (u * self.along[1] + w * self.normal[1]),
                    )
                })
                .collect()
        });
        for n in &self.nodes {
            let (gy, gz) = gusts
                .as_ref()
                .map_or((0.0, 0.0), |g| GridField::between(g, n.grid));
            let [dy, dz] = n.dofs;
            let (wy, wz) = v.map_or((0.0, 0.0), |v| (v[dy], v[dz]));
            let vy = self.speed_m_s * self.along[0] + gy - wy;
            let vz = self.speed_m_s * self.along[1] + gz - wz;
            let (fy, fz) = self.wires[n.wire].force_n_m(vy, vz);
            out[dy] += scale * fy * n.length_m;
            out[dz] += scale * fz * n.length_m;
        }
    }

    /// The aerodynamic damping of the mean wind: per loaded node, the symmetric part of
    /// ∂F/∂v_r (the force's change with the relative flow, which the wire's velocity lowers) at
    /// the mean flow U·(cos θ_A, sin θ_A), times the node's wire length, as (dof, dof, N·s/m)
    /// triplets on the lateral and vertical DOFs. For constant C_D and C_L = 0 it is
    /// ½ρD·C_D·U·(I + n nᵀ): ρ·U·D·C_D along the wind and half that across it. K_eff takes it in
    /// so that a step's update includes it (its remainder, the gusts' and the lift's part, is
    /// small); ∂F/∂v_r by central differences of the force law.
    pub fn damping_triplets(&self) -> Vec<(usize, usize, f64)> {
        let u = self.speed_m_s;
        let (vy, vz) = (u * self.along[0], u * self.along[1]);
        let h = 1e-6 * u.max(1.0);
        let mut out = Vec::with_capacity(4 * self.nodes.len());
        for n in &self.nodes {
            let wire = &self.wires[n.wire];
            let dy = |sign: f64| wire.force_n_m(vy + sign * h, vz);
            let dz = |sign: f64| wire.force_n_m(vy, vz + sign * h);
            let (py, my, pz, mz) = (dy(1.0), dy(-1.0), dz(1.0), dz(-1.0));
            let a = [
                [(py.0 - my.0) / (2.0 * h), (pz.0 - mz.0) / (2.0 * h)],
                [(py.1 - my.1) / (2.0 * h), (pz.1 - mz.1) / (2.0 * h)],
            ];
            let off = 0.5 * (a[0][1] + a[1][0]);
            let c = [[a[0][0], off], [off, a[1][1]]];
            for (i, row) in c.iter().enumerate() {
                for (j, &v) in row.iter().enumerate() {
                    out.push((n.dofs[i], n.dofs[j], v * n.length_m));
                }
            }
        }
        out
    }

    /// The nodal mean-wind load (wire at rest, no turbulence), N per degree of freedom.
    pub fn mean_load_n(&self, dofs: usize) -> Vec<f64> {
        let mut out = vec![0.0; dofs];
        self.add_forces(None, 0.0, false, 1.0, &mut out);
        out
    }

    /// The nodal load the run starts in equilibrium with (wire at rest, t = 0), N per degree
    /// of freedom: at the line's start the mean wind (the gusts fade in from there); later on
    /// the line (a window) the wind of the line's field at that time, gusts included, so that
    /// the window starts in the quasi-static state under the wind that blows then.
    pub fn start_load_n(&self, dofs: usize) -> Vec<f64> {
        let mut out = vec![0.0; dofs];
        self.add_forces(None, 0.0, true, 1.0, &mut out);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_interpolate_and_clamp() {
        let t = Table::new(&[[-10.0, 1.0], [0.0, 1.2], [10.0, 0.8]]);
        assert_eq!(t.at(-1.0), 1.0);
        assert_eq!(t.at(1.0), 0.8);
        assert!((t.at(5f64.to_radians()) - 1.0).abs() < 1e-12);
        assert!((t.at(-5f64.to_radians()) - 1.1).abs() < 1e-12);
    }

    /// With constant C_D and no lift the damping block of a node is ½ρD·C_D·U·(I + n nᵀ)·l
    /// (closed form: ρUDC_D along the mean wind, half across it), symmetric.
    #[test]
    fn damping_is_the_closed_form_for_drag() {
        let (rho, d, cd, u, theta) = (1.225, 0.014, 1.2, 25.0, 0.5f64);
        let (sin, cos) = theta.sin_cos();
        let load = AeroLoad {
            nodes: vec![Node {
                dofs: [13, 14],
                wire: 0,
                length_m: 0.25,
                grid: GridPoint {
                    index: 0,
                    weight: 0.0,
                },
            }],
            wires: vec![Wire {
                half_rho_d: 0.5 * rho * d,
                drag: Table::new(&[[0.0, cd]]),
                lift: Table::new(&[[0.0, 0.0]]),
            }],
            speed_m_s: u,
            along: [cos, sin],
            normal: [-sin, cos],
            ramp_s: 1.0,
            offset_s: 0.0,
            field: None,
        };
        let c = load.damping_triplets();
        let n = [cos, sin];
        let scale = 0.5 * rho * d * cd * u * 0.25;
        for &(i, j, v) in &c {
            let (a, b) = (i - 13, j - 13);
            let expected = scale * (f64::from(u8::from(a == b)) + n[a] * n[b]);
            assert!(
                (v - expected).abs() < 1e-7 * scale,
                "({i}, {j}): {v} vs {expected}"
            );
        }
        assert_eq!(c.len(), 4);
    }

    /// Drag along the relative flow, lift turned by +90°: magnitude ½ρD|V|²·√(C_D² + C_L²).
    #[test]
    fn force_is_drag_along_and_lift_across_the_relative_flow() {
        let w = Wire {
            half_rho_d: 0.5 * 1.225 * 0.014,
            drag: Table::new(&[[0.0, 1.2]]),
            lift: Table::new(&[[0.0, -0.3]]),
        };
        let (vy, vz) = (18.0, 6.0);
        let (fy, fz) = w.force_n_m(vy, vz);
        let q = 0.5 * 1.225 * 0.014 * (vy * vy + vz * vz);
        assert!((fy * vy + fz * vz - 1.2 * q * vy.hypot(vz)).abs() < 1e-9);
        assert!((-fy * vz + fz * vy + 0.3 * q * vy.hypot(vz)).abs() < 1e-9);
    }
}
