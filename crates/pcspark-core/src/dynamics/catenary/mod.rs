//! The catenary of one tension section (seed paper section 3.1, eq. 12): mesh, shape-finding of
//! the dropper lengths, and the finite-element [`Structure`] in static equilibrium.
//!
//! Coordinates: x along track (the line's positions, [`super::line::LineGeometry`]), y lateral,
//! z vertical up with z = 0 the reference level of the support heights (`height_m` of
//! `[[catenary.support]]`, 0 by default: the contact-wire height at the supports). A line of
//! several tension sections is built section by section and joined (`sections.rs`).
//!
//! Boundary conditions: both wires are anchored along track at the first support and tensioned
//! by balance weights (a constant force H) at the last; their end points are fixed laterally and
//! vertically. At every intermediate support the contact wire hangs on a steady arm and the
//! messenger on its support, each a vertical spring with a lumped mass, held laterally at the
//! support's stagger plus a measured deviation (`catenary.stagger_profile_m`).

mod defects;
pub mod mesh;
mod sections;
pub mod shape;

use super::config::CatenaryConfig;
use super::element::{Bar, Chord};
use super::irregularity;
use super::line::LineGeometry;
use super::structure::{GRAVITY_M_S2, Spring, Structure};
use crate::error::{Error, Result};
use mesh::WireMesh;

/// One dropper after shape-finding.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dropper {
    /// Tension section (0 for a catenary of one section).
    pub section: usize,
    /// Span index within its section.
    pub span: usize,
    /// Along-track position, m.
    pub x_m: f64,
    /// Installed length (messenger to contact-wire node), m.
    pub length_m: f64,
    /// Unstrained length, m.
    pub unstrained_length_m: f64,
    /// Static tension, N.
    pub force_n: f64,
    /// Index of its element in `Structure::bars`.
    pub bar: usize,
}

/// An intermediate support of the contact wire (steady arm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Support {
    /// Tension section (0 for a catenary of one section).
    pub section: usize,
    /// Support index s within its section.
    pub index: usize,
    /// Along-track position, m.
    pub x_m: f64,
    /// Contact-wire node.
    pub node: usize,
    /// Static vertical reaction of the steady arm, N.
    pub force_n: f64,
}

/// The catenary model in its static equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct Catenary {
    /// The finite-element structure (reference configuration = static equilibrium).
    pub structure: Structure,
    /// Per tension section: its contact-wire nodes in along-track order.
    pub contact_wires: Vec<Vec<usize>>,
    /// Per tension section: its messenger nodes in along-track order.
    pub messenger_wires: Vec<Vec<usize>>,
    /// Every dropper.
    pub droppers: Vec<Dropper>,
    /// The intermediate steady arms.
    pub supports: Vec<Support>,
    /// Largest out-of-balance force of the shape-found state at a free degree of freedom, N.
    pub shape_residual_n: f64,
}

impl Catenary {
    /// Mesh the tension section, find its designed static shape and dropper lengths, then
    /// apply its defects (`catenary.defects`) and find the static equilibrium they give.
    pub fn build(cat: &CatenaryConfig, element_length_m: f64) -> Result<Catenary> {
        let line = cat.geometry();
        let mesh = WireMesh::new(&line, element_length_m);
        let nodal = NodalMasses::new(cat, &mesh);
        let shape = find_shape(cat, &line, &mesh, &nodal)?;
        let mut c = assemble(cat, &mesh, &nodal, &shape)?;
        c.balance_supports();
        c.apply_defects(cat, &line)?;
        Ok(c)
    }

    /// The vertical-plane model of this catenary (`simulation.vertical_plane`): every
    /// along-track and lateral degree of freedom fixed at the static state and every wire cable
    /// element replaced by its taut-string [`Chord`] (constant horizontal tension); droppers,
    /// bending, springs and masses unchanged. The static state stays an equilibrium, since each
    /// chord carries its cable's vertical force there.
    pub fn into_vertical_plane(mut self) -> Catenary {
        let s = &mut self.structure;
        let zero = vec![0.0; s.dofs()];
        let bars = std::mem::take(&mut s.bars);
        let mut is_dropper = vec![false; bars.len()];
        for d in &mut self.droppers {
            is_dropper[d.bar] = true;
            s.bars.push(bars[d.bar]);
            d.bar = s.bars.len() - 1;
        }
        for (bar, _) in bars.iter().zip(&is_dropper).filter(|(_, d)| !**d) {
            let st = s.bar_state(bar, &zero);
            s.chords.push(Chord {
                nodes: bar.nodes,
                stiffness_n_m: st.force_n / st.l_m,
            });
        }
        s.keep_vertical_only();
        self
    }

    /// Vertical position of contact wire `wire` at `x_m` for displacements `u` (linear shape
    /// functions of the element containing x, clamped to the wire's ends), and the element's
    /// two nodes and weights.
    pub fn contact_point(&self, wire: usize, u: &[f64], x_m: f64) -> (f64, [usize; 2], [f64; 2]) {
        let (nodes, w) = self.element_at(wire, x_m);
        let s = &self.structure;
        let [a, b] = nodes;
        let z = w[0] * (s.coords[a][2] + u[s.dof(a, 2)]) + w[1] * (s.coords[b][2] + u[s.dof(b, 2)]);
        (z, nodes, w)
    }

    /// Lateral position of contact wire `wire` at `x_m` for displacements `u`, m.
    pub fn lateral_m(&self, wire: usize, u: &[f64], x_m: f64) -> f64 {
        let (nodes, w) = self.element_at(wire, x_m);
        let s = &self.structure;
        (0..2)
            .map(|k| w[k] * (s.coords[nodes[k]][1] + u[s.dof(nodes[k], 1)]))
            .sum()
    }

    /// The element of contact wire `wire` that holds `x_m` (the end element beyond its ends):
    /// its two nodes and the linear shape functions' weights at x.
    fn element_at(&self, wire: usize, x_m: f64) -> ([usize; 2], [f64; 2]) {
        let nodes = &self.contact_wires[wire];
        let s = &self.structure;
        let k = nodes
            .partition_point(|&n| s.coords[n][0] <= x_m)
            .clamp(1, nodes.len() - 1);
        let (a, b) = (nodes[k - 1], nodes[k]);
        let (xa, xb) = (s.coords[a][0], s.coords[b][0]);
        let t = ((x_m - xa) / (xb - xa)).clamp(0.0, 1.0);
        ([a, b], [1.0 - t, t])
    }

    /// The nodes of contact wire `wire` further along the track than `node`.
    pub fn contact_nodes_ahead(&self, wire: usize, node: usize) -> &[usize] {
        let s = &self.structure;
        let x = s.coords[node][0];
        let nodes = &self.contact_wires[wire];
        let k = nodes.partition_point(|&n| s.coords[n][0] <= x);
        &nodes[k..]
    }

    /// Along-track positions of the two ends (anchors) of contact wire `wire`, m.
    pub fn wire_ends_m(&self, wire: usize) -> (f64, f64) {
        let nodes = &self.contact_wires[wire];
        let x = |n: usize| self.structure.coords[n][0];
        (x(nodes[0]), x(nodes[nodes.len() - 1]))
    }

    /// The contact wire in running at `x_m`: of the wires that span x, the lowest in the static
    /// state (the first of equal ones); the nearest wire's end beyond every wire.
    pub fn running_wire(&self, x_m: f64) -> usize {
        let coords = &self.structure.coords;
        let height = |w: usize| {
            let (a, b) = self.wire_ends_m(w);
            if !(a..=b).contains(&x_m) {
                return f64::INFINITY;
            }
            let (nodes, weights) = self.element_at(w, x_m);
            weights[0] * coords[nodes[0]][2] + weights[1] * coords[nodes[1]][2]
        };
        (0..self.contact_wires.len())
            .min_by(|&a, &b| height(a).total_cmp(&height(b)).then(a.cmp(&b)))
            .unwrap_or(0)
    }

    /// Put the static reaction of every support spring into the constant load, so that the
    /// shape-found state is an exact equilibrium, and record the remaining out-of-balance force.
    fn balance_supports(&mut self) {
        let s = &mut self.structure;
        let r = s.static_residual(&vec![0.0; s.dofs()]);
        for sp in &s.springs {
            s.load_n[sp.dof] += r[sp.dof];
        }
        for sup in &mut self.supports {
            sup.force_n = r[s.dof(sup.node, 2)];
        }
        self.shape_residual_n = self.out_of_balance_n();
    }

    /// Largest out-of-balance force of the reference state at a degree of freedom without a
    /// support spring, N.
    fn out_of_balance_n(&self) -> f64 {
        let s = &self.structure;
        let r = s.static_residual(&vec![0.0; s.dofs()]);
        let mut spring_dof = vec![false; s.dofs()];
        for sp in &s.springs {
            spring_dof[sp.dof] = true;
        }
        (0..r.len())
            .filter(|&i| !spring_dof[i])
            .map(|i| r[i].abs())
            .fold(0.0, f64::max)
    }
}

/// Lumped masses of the two wires' nodes (wire, clamps, supports; dropper halves added later).
struct NodalMasses {
    contact_kg: Vec<f64>,
    messenger_kg: Vec<f64>,
}

impl NodalMasses {
    fn new(cat: &CatenaryConfig, mesh: &WireMesh) -> NodalMasses {
        let wire = |rho: f64| -> Vec<f64> {
            (0..mesh.x_m.len())
                .map(|i| {
                    let (l, r) = mesh.spacings(i);
                    rho * 0.5 * (l + r)
                })
                .collect()
        };
        let mut contact_kg = wire(cat.contact_wire.mass_kg_m);
        let mut messenger_kg = wire(cat.messenger_wire.mass_kg_m);
        for span in &mesh.droppers {
            for &i in span {
                contact_kg[i] += cat.droppers.clamp_contact_kg;
                messenger_kg[i] += cat.droppers.clamp_messenger_kg;
            }
        }
        for &i in &mesh.supports[1..mesh.supports.len() - 1] {
            contact_kg[i] += cat.steady_arm.mass_kg;
            messenger_kg[i] += cat.messenger_support.mass_kg;
        }
        NodalMasses {
            contact_kg,
            messenger_kg,
        }
    }
}

/// Shape of both wires (y and z of every node) and the dropper forces.
struct Shape {
    contact_y: Vec<f64>,
    messenger_y: Vec<f64>,
    contact_z: Vec<f64>,
    messenger_z: Vec<f64>,
    /// Dropper tension per dropper in mesh order, N.
    dropper_force_n: Vec<f64>,
    /// Dropper installed length, m.
    dropper_length_m: Vec<f64>,
}

fn find_shape(
    cat: &CatenaryConfig,
    line: &LineGeometry,
    mesh: &WireMesh,
    nodal: &NodalMasses,
) -> Result<Shape> {
    let n = mesh.x_m.len();
    let dropper_nodes: Vec<usize> = mesh.droppers.iter().flatten().copied().collect();
    let dropper_heights: Vec<f64> = line
        .spans
        .iter()
        .enumerate()
        .flat_map(|(s, span)| {
            span.dropper_positions_m
                .iter()
                .map(move |&p| line.dropper_height_m(s, p))
        })
        .collect();
    let mut lateral: Vec<Option<f64>> = vec![None; n];
    for (support, &i) in line.supports.iter().zip(&mesh.supports) {
        let measured = irregularity::profile_m(&cat.stagger_profile_m, mesh.x_m[i]);
        lateral[i] = Some(support.stagger_m + measured);
    }
    // Each wire's lateral shape with its own tension and E·I; they differ only within the
    // bending boundary layer √(EI/T) ≈ 0.1 m of the supports, so the droppers stay vertical.
    let contact_y = shape::solve(
        mesh,
        cat.contact_wire.tension_n,
        cat.contact_wire.ei_n_m2,
        &vec![0.0; n],
        &lateral,
    )?
    .w_m;
    let messenger_y = shape::solve(
        mesh,
        cat.messenger_wire.tension_n,
        cat.messenger_wire.ei_n_m2,
        &vec![0.0; n],
        &lateral,
    )?
    .w_m;
    let mut cw_fixed: Vec<Option<f64>> = vec![None; n];
    let mut mw_fixed: Vec<Option<f64>> = vec![None; n];
    for (support, &i) in line.supports.iter().zip(&mesh.supports) {
        cw_fixed[i] = Some(support.height_m);
        mw_fixed[i] = Some(support.height_m + support.encumbrance_m);
    }
    for (k, &i) in dropper_nodes.iter().enumerate() {
        cw_fixed[i] = Some(dropper_heights[k]);
    }
    let mut lengths = vec![cat.encumbrance_m; dropper_nodes.len()];
    let mut result = None;
    // The dropper weight depends on the dropper length, which depends on the messenger sag:
    // a fixed point that converges to 1e-6 m within a few passes.
    for _ in 0..8 {
        let half_dropper: Vec<f64> = lengths
            .iter()
            .map(|l| 0.5 * cat.droppers.mass_kg_m * l)
            .collect();
        let mut cw_load: Vec<f64> = nodal.contact_kg.iter().map(|m| -m * GRAVITY_M_S2).collect();
        let mut mw_load: Vec<f64> = nodal
            .messenger_kg
            .iter()
            .map(|m| -m * GRAVITY_M_S2)
            .collect();
        for (k, &i) in dropper_nodes.iter().enumerate() {
            cw_load[i] -= half_dropper[k] * GRAVITY_M_S2;
        }
        let cw = shape::solve(
            mesh,
            cat.contact_wire.tension_n,
            cat.contact_wire.ei_n_m2,
            &cw_load,
            &cw_fixed,
        )?;
        let forces: Vec<f64> = dropper_nodes.iter().map(|&i| cw.reaction_n[i]).collect();
        for (k, &i) in dropper_nodes.iter().enumerate() {
            mw_load[i] -= forces[k] + half_dropper[k] * GRAVITY_M_S2;
        }
        let mw = shape::solve(
            mesh,
            cat.messenger_wire.tension_n,
            cat.messenger_wire.ei_n_m2,
            &mw_load,
            &mw_fixed,
        )?;
        let new_lengths: Vec<f64> = dropper_nodes
            .iter()
            .map(|&i| mw.w_m[i] - cw.w_m[i])
            .collect();
        let change = new_lengths
            .iter()
            .zip(&lengths)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        lengths = new_lengths;
        result = Some((cw.w_m, mw.w_m, forces));
        if change < 1e-9 {
            break;
        }
    }
    let (contact_z, messenger_z, dropper_force_n) = result.expect("at least one pass");
    check_droppers(cat, mesh, &lengths, &dropper_force_n)?;
    Ok(Shape {
        contact_y,
        messenger_y,
        contact_z,
        messenger_z,
        dropper_force_n,
        dropper_length_m: lengths,
    })
}

fn check_droppers(
    cat: &CatenaryConfig,
    mesh: &WireMesh,
    lengths: &[f64],
    forces: &[f64],
) -> Result<()> {
    let at = mesh
        .droppers
        .iter()
        .enumerate()
        .flat_map(|(s, span)| (0..span.len()).map(move |j| (s, j)));
    for ((s, j), (&l, &f)) in at.zip(lengths.iter().zip(forces)) {
        let path = format!("{}[{j}] (span {s})", cat.dropper_path(s).0);
        if l.is_nan() || l <= 0.0 {
            return Err(Error::Config {
                path,
                message: format!(
                    "shape-finding gives a dropper length of {l:.4} m: the messenger sags below the contact wire (encumbrance too small for the tensions)"
                ),
            });
        }
        if f.is_nan() || f <= 0.0 {
            return Err(Error::Config {
                path,
                message: format!(
                    "shape-finding gives a dropper force of {f:.3} N: a dropper would be in compression (pre-sag too large?)"
                ),
            });
        }
    }
    Ok(())
}

fn assemble(
    cat: &CatenaryConfig,
    mesh: &WireMesh,
    nodal: &NodalMasses,
    shape: &Shape,
) -> Result<Catenary> {
    let n = mesh.x_m.len();
    let mut s = Structure::default();
    let contact_nodes: Vec<usize> = (0..n)
        .map(|i| s.add_node([mesh.x_m[i], shape.contact_y[i], shape.contact_z[i]]))
        .collect();
    let messenger_nodes: Vec<usize> = (0..n)
        .map(|i| s.add_node([mesh.x_m[i], shape.messenger_y[i], shape.messenger_z[i]]))
        .collect();
    add_wire(
        &mut s,
        &contact_nodes,
        &nodal.contact_kg,
        cat.contact_wire.tension_n,
        cat.contact_wire.ea_n,
    );
    add_wire(
        &mut s,
        &messenger_nodes,
        &nodal.messenger_kg,
        cat.messenger_wire.tension_n,
        cat.messenger_wire.ea_n,
    );
    s.bends.extend(shape::bends(
        mesh,
        cat.contact_wire.ei_n_m2,
        contact_nodes[0],
    ));
    s.bends.extend(shape::bends(
        mesh,
        cat.messenger_wire.ei_n_m2,
        messenger_nodes[0],
    ));
    let droppers = add_droppers(&mut s, cat, mesh, shape, &contact_nodes, &messenger_nodes);
    let supports = add_supports(&mut s, cat, mesh, &contact_nodes, &messenger_nodes);
    Ok(Catenary {
        structure: s,
        contact_wires: vec![contact_nodes],
        messenger_wires: vec![messenger_nodes],
        droppers,
        supports,
        shape_residual_n: f64::NAN,
    })
}

/// Cable elements along a wire with the unstrained lengths that carry the horizontal tension H
/// in the shape-found geometry (N = H·l/Δx), masses, end conditions and the balance weight.
fn add_wire(s: &mut Structure, nodes: &[usize], mass_kg: &[f64], tension_n: f64, ea_n: f64) {
    for w in nodes.windows(2) {
        let (a, b) = (s.coords[w[0]], s.coords[w[1]]);
        let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let force = tension_n * l / d[0];
        s.bars.push(Bar {
            nodes: [w[0], w[1]],
            l0_m: Bar::unstrained_length_m(l, force, ea_n),
            ea_n,
            tension_only: false,
        });
    }
    for (k, &node) in nodes.iter().enumerate() {
        s.add_mass(node, mass_kg[k]);
    }
    let (first, last) = (nodes[0], nodes[nodes.len() - 1]);
    for axis in 0..3 {
        s.fix(first, axis);
    }
    s.fix(last, 1);
    s.fix(last, 2);
    let along = s.dof(last, 0);
    s.load_n[along] += tension_n;
}

fn add_droppers(
    s: &mut Structure,
    cat: &CatenaryConfig,
    mesh: &WireMesh,
    shape: &Shape,
    cw: &[usize],
    mw: &[usize],
) -> Vec<Dropper> {
    let d = &cat.droppers;
    let mut out = Vec::new();
    let in_span = mesh
        .droppers
        .iter()
        .enumerate()
        .flat_map(|(s, span)| span.iter().map(move |&i| (s, i)));
    for (k, (span, i)) in in_span.enumerate() {
        let (length, force) = (shape.dropper_length_m[k], shape.dropper_force_n[k]);
        let l0 = Bar::unstrained_length_m(length, force, d.ea_n);
        s.bars.push(Bar {
            nodes: [cw[i], mw[i]],
            l0_m: l0,
            ea_n: d.ea_n,
            tension_only: true,
        });
        s.add_mass(cw[i], 0.5 * d.mass_kg_m * length);
        s.add_mass(mw[i], 0.5 * d.mass_kg_m * length);
        out.push(Dropper {
            section: 0,
            span,
            x_m: mesh.x_m[i],
            length_m: length,
            unstrained_length_m: l0,
            force_n: force,
            bar: s.bars.len() - 1,
        });
    }
    out
}

fn add_supports(
    s: &mut Structure,
    cat: &CatenaryConfig,
    mesh: &WireMesh,
    cw: &[usize],
    mw: &[usize],
) -> Vec<Support> {
    let mut out = Vec::new();
    let intermediate = mesh.supports.len() - 1;
    for (index, &i) in mesh.supports.iter().enumerate().take(intermediate).skip(1) {
        s.springs.push(Spring {
            dof: s.dof(cw[i], 2),
            stiffness_n_m: cat.steady_arm.stiffness_n_m,
        });
        s.springs.push(Spring {
            dof: s.dof(mw[i], 2),
            stiffness_n_m: cat.messenger_support.stiffness_n_m,
        });
        s.fix(cw[i], 1);
        s.fix(mw[i], 1);
        out.push(Support {
            section: 0,
            index,
            x_m: mesh.x_m[i],
            node: cw[i],
            force_n: 0.0,
        });
    }
    out
}
