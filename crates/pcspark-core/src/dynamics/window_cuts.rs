//! The cut ends of a travelling window in wind: the long line's along-track state.
//!
//! Under the wind's lift and blow-off every span's wires change length (the lifted messenger
//! shortens), the wires slide along the track towards or away from their balance weights by
//! different amounts, and the droppers, inclined along the track, carry tension from the
//! messenger to the contact wire: the more, the longer the section (docs/dynamics.md, "In
//! wind"). A window cut out of the line as a section of its own, anchored at its first support
//! and tensioned by the weights' force at its last, has neither that slide nor that tension.
//! So in wind each cut end of a window's wire is held where the whole line's mean-wind static
//! solution puts it ([`LineStatics`]), along the track and in height: a stiff grounded spring on
//! each of the two degrees of freedom, loaded to hold it at the line's displacement. The wire
//! then slides, carries tension and lifts in the window as in the line. The line's own ends (its anchors
//! and weights) stay as they are.

use super::aero::{AeroLoad, FieldFrame};
use super::catenary::Catenary;
use super::config::Config;
use super::statics;
use super::structure::Spring;
use super::wind_config::{Turbulence, WindConfig};
use crate::error::Result;

/// Stiffness of the spring that holds a cut end along the track, N/m: it holds the end within
/// ΔT/k of the line's displacement, ≈ 10⁻⁶ m for the ≈ 1 kN a wire's tension differs from its
/// weight's in strong wind.
const CUT_END_STIFFNESS_N_M: f64 = 1e9;

/// Two ends closer than this along the track are the same end, m.
const SAME_END_M: f64 = 1e-6;

/// Along-track and vertical displacement of every node of one wire of the line in the mean
/// wind: (x, [u_x, u_z]), m, in along-track order.
type WireSlide = Vec<(f64, [f64; 2])>;

/// The held axes of a cut end: along the track and vertical (laterally a cut end, at a support,
/// is held at its stagger as in the line).
const HELD_AXES: [usize; 2] = [0, 2];

/// The whole line's along-track state in the mean wind (no train), per tension section.
#[derive(Debug, Clone, PartialEq)]
pub struct LineStatics {
    contact: Vec<WireSlide>,
    messenger: Vec<WireSlide>,
}

impl LineStatics {
    /// The mean-wind static solution of the line of `config` run at `speed_m_s`; `None` in calm
    /// air and in the vertical plane (no along-track freedom).
    pub fn solve(config: &Config, speed_m_s: f64) -> Result<Option<LineStatics>> {
        let Some(wind) = config.wind.as_ref().filter(|w| w.active()) else {
            return Ok(None);
        };
        if config.simulation.vertical_plane {
            return Ok(None);
        }
        let line = Catenary::build_line(&config.sections(), config.simulation.element_length_m)?;
        let s = &line.structure;
        // The mean load needs no turbulent field.
        let steady = WindConfig {
            turbulence: Turbulence::None,
            ..wind.clone()
        };
        let frame = FieldFrame::of_line(config, speed_m_s);
        let duration_s = config.run_duration_s(speed_m_s);
        let load = match AeroLoad::for_catenary(&line, &steady, &frame, duration_s)? {
            Some(aero) => aero.mean_load_n(s.dofs()),
            None => return Ok(None),
        };
        let u = statics::solve(s, &load, 1e-4)?;
        let slide = |wires: &[Vec<usize>]| -> Vec<WireSlide> {
            wires
                .iter()
                .map(|nodes| {
                    nodes
                        .iter()
                        .map(|&n| (s.coords[n][0], HELD_AXES.map(|a| u[s.dof(n, a)])))
                        .collect()
                })
                .collect()
        };
        Ok(Some(LineStatics {
            contact: slide(&line.contact_wires),
            messenger: slide(&line.messenger_wires),
        }))
    }

    /// Hold every cut end of the wires of `catenary` (a window's, whose section j is the line's
    /// section `sections[j]`) along the track at the line's displacement there.
    pub fn hold_cut_ends(&self, catenary: &mut Catenary, sections: &[usize]) {
        let s = &mut catenary.structure;
        let zero = vec![0.0; s.dofs()];
        let mut reference_n = vec![0.0; s.dofs()];
        s.add_internal_force(&zero, &mut reference_n);
        let wires = catenary
            .contact_wires
            .iter()
            .zip(sections.iter().map(|&k| &self.contact[k]))
            .chain(
                catenary
                    .messenger_wires
                    .iter()
                    .zip(sections.iter().map(|&k| &self.messenger[k])),
            );
        for (nodes, line) in wires {
            for node in [nodes[0], nodes[nodes.len() - 1]] {
                let x = s.coords[node][0];
                let (first, last) = (line[0].0, line[line.len() - 1].0);
                if (x - first).abs() < SAME_END_M || (x - last).abs() < SAME_END_M {
                    continue;
                }
                let held = held_at(line, x);
                for (axis, target_m) in HELD_AXES.into_iter().zip(held) {
                    let dof = s.dof(node, axis);
                    s.fixed[dof] = false;
                    s.springs.push(Spring {
                        dof,
                        stiffness_n_m: CUT_END_STIFFNESS_N_M,
                    });
                    // The reference state stays in balance; the spring pulls the end to the line's.
                    s.load_n[dof] = reference_n[dof] + CUT_END_STIFFNESS_N_M * target_m;
                }
            }
        }
    }
}

/// A wire's held displacements at `x_m`, linear between its nodes, m.
fn held_at(line: &[(f64, [f64; 2])], x_m: f64) -> [f64; 2] {
    let k = line
        .partition_point(|&(x, _)| x < x_m)
        .clamp(1, line.len() - 1);
    let ((xa, ua), (xb, ub)) = (line[k - 1], line[k]);
    if xb - xa <= SAME_END_M {
        return ub;
    }
    let w = (x_m - xa) / (xb - xa);
    [0, 1].map(|i| ua[i] + (ub[i] - ua[i]) * w)
}
