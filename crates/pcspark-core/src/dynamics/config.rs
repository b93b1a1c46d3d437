//! The data that describes one pantograph–catenary run, as read from TOML.
//!
//! Every struct rejects unknown keys (`deny_unknown_fields`); [`Config::from_toml`] reports the
//! offending key with its path. [`Config::validate`] checks every number before anything is
//! built, so a bad file fails before any time stepping. SI units, named in the field names.

use super::defect_config::{self, DefectConfig};
use super::line::LineGeometry;
pub use super::line_config::{LineConfig, SpanConfig, SupportPointConfig};
use super::travelling_window_config::TravellingWindowConfig;
use super::wind_config::WindConfig;
use crate::check;
use crate::error::{Error, Result};
use crate::limits;
use serde::{Deserialize, Serialize};

/// A complete run description: catenary, pantograph(s), contact, train and numerics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Free text naming the model and its sources.
    #[serde(default)]
    pub name: String,
    /// The overhead contact line: its (first) tension section.
    pub catenary: CatenaryConfig,
    /// The further tension sections of a line (`[[line.section]]`), each overlapping the one
    /// before (absent: a catenary of one section).
    #[serde(default, skip_serializing_if = "LineConfig::is_empty")]
    pub line: LineConfig,
    /// The pantograph model (every pantograph of the train is the same model).
    pub pantograph: PantographConfig,
    /// Penalty contact between collector head and contact wire.
    pub contact: ContactConfig,
    /// Pantograph positions on the train.
    #[serde(default)]
    pub train: TrainConfig,
    /// Time step, mesh and evaluation window.
    pub simulation: SimulationConfig,
    /// Contact-wire irregularity (eq. 17) and measured height profile.
    #[serde(default)]
    pub irregularity: IrregularityConfig,
    /// Wind on the catenary (absent: calm air).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind: Option<WindConfig>,
}

/// One wire (contact or messenger): tension and section properties.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WireConfig {
    /// Horizontal tension, N.
    pub tension_n: f64,
    /// Mass per unit length, kg/m.
    pub mass_kg_m: f64,
    /// Axial stiffness E·A, N.
    pub ea_n: f64,
    /// Bending stiffness E·I, N·m² (0 for a pure cable).
    #[serde(default)]
    pub ei_n_m2: f64,
}

/// Droppers: positions in every span, section and clamps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DropperConfig {
    /// Distances of the droppers from the span's first support, m (in every span that does not
    /// give its own `dropper_positions_m`).
    #[serde(default)]
    pub positions_m: Vec<f64>,
    /// Mass per unit length, kg/m.
    pub mass_kg_m: f64,
    /// Axial stiffness E·A, N (tension only: a dropper is slack when compressed).
    pub ea_n: f64,
    /// Clamp mass on the contact wire, kg.
    #[serde(default)]
    pub clamp_contact_kg: f64,
    /// Clamp mass on the messenger wire, kg.
    #[serde(default)]
    pub clamp_messenger_kg: f64,
}

/// A support modelled as a vertical spring with a lumped mass (steady arm or messenger support).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SupportConfig {
    /// Vertical stiffness, N/m.
    pub stiffness_n_m: f64,
    /// Lumped mass at the wire node, kg.
    #[serde(default)]
    pub mass_kg: f64,
}

/// Rayleigh damping C = α·M + β·K of the catenary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct DampingConfig {
    /// Mass-proportional coefficient α, 1/s.
    #[serde(default)]
    pub alpha_1_s: f64,
    /// Stiffness-proportional coefficient β, s.
    #[serde(default)]
    pub beta_s: f64,
}

/// The catenary of one tension section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CatenaryConfig {
    /// Number of spans, all of `span_length_m` (absent when the spans are `[[catenary.span]]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spans: Option<usize>,
    /// Span length, m (with `spans`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub span_length_m: Option<f64>,
    /// Spans of their own, one table each, in along-track order (instead of `spans` and
    /// `span_length_m`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub span: Vec<SpanConfig>,
    /// Supports of their own, one table per support (spans + 1, the two ends included), or none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub support: Vec<SupportPointConfig>,
    /// Along-track position of the first support, m (default 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub start_m: f64,
    /// Encumbrance (messenger above contact wire at the supports), m (a support's own
    /// `encumbrance_m` overrides it).
    pub encumbrance_m: f64,
    /// Contact-wire pre-sag at mid-span, m (parabolic between the first and the last dropper).
    #[serde(default)]
    pub presag_m: f64,
    /// Stagger: lateral offset of both wires at the supports, alternating ±, m.
    #[serde(default)]
    pub stagger_m: f64,
    /// Measured deviation of the stagger as `[[x_m, dy_m], ...]`, added to the designed stagger
    /// at every support (linear interpolation, zero outside the table), m.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stagger_profile_m: Vec<[f64; 2]>,
    /// Contact wire.
    pub contact_wire: WireConfig,
    /// Messenger wire.
    pub messenger_wire: WireConfig,
    /// Droppers.
    pub droppers: DropperConfig,
    /// Steady arm (registration) at every intermediate support of the contact wire.
    pub steady_arm: SupportConfig,
    /// Messenger support at every intermediate support.
    pub messenger_support: SupportConfig,
    /// Structural damping.
    #[serde(default)]
    pub damping: DampingConfig,
    /// Defects applied to the shape-found design: missing and slack droppers, hard points.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub defects: Vec<DefectConfig>,
}

/// Lumped-mass pantograph (eq. 11) with any number of levels, head first.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PantographConfig {
    /// Masses, kg, head (in contact) first, lowest frame last.
    pub masses_kg: Vec<f64>,
    /// Stiffnesses, N/m: entry i joins mass i to mass i+1; the last joins the lowest mass to the roof.
    pub stiffness_n_m: Vec<f64>,
    /// Dampings, N·s/m, paired like `stiffness_n_m`.
    pub damping_n_s_m: Vec<f64>,
    /// Static uplift on the lowest mass, N.
    pub static_uplift_n: f64,
    /// Aerodynamic uplift coefficient: F = static + coeff·v², v in km/h, N·h²/km².
    #[serde(default)]
    pub aero_uplift_n_h2_km2: f64,
    /// Working width of the collector head, m: a run warns when the contact point's lateral
    /// position leaves ±half of it (dewirement risk). Default 1.2 m [chosen: the conducting range
    /// of a 1 600 mm head, EN 50367].
    #[serde(default = "default_working_width")]
    pub working_width_m: f64,
}

fn default_working_width() -> f64 {
    1.2
}

/// Penalty contact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactConfig {
    /// Penalty stiffness k_s, N/m.
    pub stiffness_n_m: f64,
}

/// Pantograph positions on the train.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainConfig {
    /// Distance of every pantograph behind the leading one, m (first entry 0).
    pub pantograph_offsets_m: Vec<f64>,
}

impl Default for TrainConfig {
    fn default() -> Self {
        TrainConfig {
            pantograph_offsets_m: vec![0.0],
        }
    }
}

/// Numerics and evaluation window.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationConfig {
    /// Time step, s.
    pub dt_s: f64,
    /// Target element length of both wires, m (dropper and support points are always nodes).
    pub element_length_m: f64,
    /// First span of the evaluation window (0-based).
    pub evaluation_first_span: usize,
    /// Number of spans in the evaluation window.
    pub evaluation_spans: usize,
    /// Cut-off of the EN 50318 low-pass filter, Hz.
    #[serde(default = "default_filter_hz")]
    pub filter_hz: f64,
    /// Start of the leading pantograph, m from the first support (default: one span in).
    #[serde(default)]
    pub start_m: Option<f64>,
    /// End of the run: position of the trailing pantograph, m (default: window end + one span).
    #[serde(default)]
    pub end_m: Option<f64>,
    /// Run the line window after window, each window its own model
    /// ([`super::travelling_window`]); absent: the whole line is one model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub travelling_window: Option<TravellingWindowConfig>,
    /// Newmark β (1/4: average acceleration, unconditionally stable, no numerical damping).
    #[serde(default = "default_newmark_beta")]
    pub newmark_beta: f64,
    /// Newmark γ (1/2: second order).
    #[serde(default = "default_newmark_gamma")]
    pub newmark_gamma: f64,
    /// Convergence tolerance on the largest residual force, N.
    #[serde(default = "default_tolerance_n")]
    pub tolerance_n: f64,
    /// Largest number of modified-Newton iterations per step.
    #[serde(default = "default_max_iterations")]
    pub max_iterations: usize,
    /// Vertical-plane model (default `false`: full 3-D): only the vertical degree of freedom of
    /// the wire nodes moves and the wires are taut strings with their static horizontal tension
    /// ([`super::catenary::Catenary::into_vertical_plane`]). About 3× faster; the EN 50318
    /// statistics agree with the 3-D model to second order in the wire slopes (docs/dynamics.md).
    #[serde(default)]
    pub vertical_plane: bool,
    /// Linearised cables (default `false`: the geometrically exact cable elements, the
    /// reference): the wire elements linearised about the static equilibrium, droppers and
    /// contact nonlinear, one element pass and one solve per step ([`super::linear`]). 2.0–2.5×
    /// faster; within the tolerances of `benches/accuracy_table.py` on the 2002 cases, not on
    /// every 2018 one (up to 1.7 N on an actual extreme, 0.8 % on σ 5–20 Hz of a trailing
    /// pantograph: docs/dynamics.md).
    #[serde(default)]
    pub linearised_cables: bool,
    /// How the geometrically exact cable forces are iterated in a step: `"one-pass"`
    /// evaluates them once per step, at the predictor, and carries their change over the step's
    /// update into the next step's residual (contact and droppers are still iterated to the
    /// tolerance, [`super::linear`]); `"converged"` (the reference) re-evaluates the whole
    /// residual after every update until it is within the tolerance. With linear cables (the
    /// linearised and the vertical-plane models) the one pass is exact apart from the wind's
    /// aerodynamic damping, whose change over a step's update is lagged; in wind the exact
    /// cables' one pass is taken about the mean-wind equilibrium (docs/dynamics.md).
    #[serde(default)]
    pub stepping: Stepping,
}

/// The modified-Newton stepping ([`SimulationConfig::stepping`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stepping {
    /// One element pass per step (the default: the EN 50318 statistics agree with
    /// `Converged` within 0.01 % and 0.02 N, docs/dynamics.md, at about half the run time).
    #[default]
    OnePass,
    /// The full residual iterated to the tolerance (the reference).
    Converged,
}

fn default_filter_hz() -> f64 {
    20.0
}
fn default_newmark_beta() -> f64 {
    0.25
}
fn default_newmark_gamma() -> f64 {
    0.5
}
/// 0.1 N: the slowest residuals are along track, where 0.1 N is 2 nm of cable stretch; the
/// EN 50318 statistics change by < 1e-3 N against 0.01 N and < 1e-4 N from 1e-3 to 0.01 N
/// (docs/dynamics.md), at 25 % fewer iterations.
fn default_tolerance_n() -> f64 {
    0.1
}
fn default_max_iterations() -> usize {
    40
}

/// Contact-wire geometry deviations applied to the running surface.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct IrregularityConfig {
    /// Amplitude A of the harmonic irregularity (eq. 17), m.
    #[serde(default)]
    pub amplitude_m: f64,
    /// Wavelength λ of the harmonic irregularity, m.
    #[serde(default)]
    pub wavelength_m: Option<f64>,
    /// Measured height deviation as `[[x_m, dz_m], ...]`, linearly interpolated, zero outside.
    #[serde(default)]
    pub profile_m: Vec<[f64; 2]>,
}

impl Config {
    /// Parse and validate a TOML document.
    pub fn from_toml(text: &str) -> Result<Config> {
        let cfg: Config = crate::toml_file::from_toml(text)?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// Serialise back to TOML (the same data `from_toml` reads).
    pub fn to_toml(&self) -> Result<String> {
        toml::to_string(self).map_err(|e| Error::Config {
            path: String::new(),
            message: e.to_string(),
        })
    }

    /// Check every number and the geometry; called by every builder.
    pub fn validate(&self) -> Result<()> {
        self.catenary.validate()?;
        self.validate_line()?;
        self.pantograph.validate()?;
        check::positive("contact.stiffness_n_m", self.contact.stiffness_n_m, "N/m")?;
        self.validate_train()?;
        self.validate_simulation()?;
        self.irregularity.validate()?;
        if let Some(w) = &self.wind {
            let g = self.line_geometry();
            w.validate(g.shortest_span_m(), g.length_m())?;
        }
        Ok(())
    }

    fn validate_train(&self) -> Result<()> {
        let offsets = &self.train.pantograph_offsets_m;
        if offsets.is_empty() || offsets[0] != 0.0 {
            return Err(Error::config(
                "train.pantograph_offsets_m",
                "must start with 0 (the leading pantograph)",
            ));
        }
        for (i, w) in offsets.windows(2).enumerate() {
            if w[1].is_nan() || w[1] <= w[0] || !w[1].is_finite() {
                return Err(Error::out_of_range(
                    format!("train.pantograph_offsets_m[{}]", i + 1),
                    w[1],
                    format!("({}, inf)", w[0]),
                    "m",
                ));
            }
        }
        Ok(())
    }

    fn validate_simulation(&self) -> Result<()> {
        let s = &self.simulation;
        check::positive("simulation.dt_s", s.dt_s, "s")?;
        let shortest = self
            .sections()
            .iter()
            .map(|c| c.geometry().shortest_interval_m())
            .fold(f64::INFINITY, f64::min);
        check::within(
            "simulation.element_length_m",
            s.element_length_m,
            1e-3,
            f64::INFINITY,
            "m",
        )?;
        if s.element_length_m > shortest.max(1e-3) {
            return Err(Error::config(
                "simulation.element_length_m",
                format!(
                    "{} m is longer than the shortest interval between the droppers and \
                     supports of a span, {shortest:.4} m (catenary.droppers.positions_m, \
                     catenary.span[i].dropper_positions_m): place the droppers further apart \
                     or give an element length in [0.001, {:.4}] m",
                    s.element_length_m,
                    shortest.max(1e-3)
                ),
            ));
        }
        self.validate_mesh_size()?;
        let spans = self.line_geometry().span_count();
        if s.evaluation_spans == 0 || s.evaluation_first_span + s.evaluation_spans > spans - 1 {
            return Err(Error::config(
                "simulation.evaluation_spans",
                format!(
                    "window of {} span(s) from span {} must lie inside spans 0..{} and not touch the last span",
                    s.evaluation_spans, s.evaluation_first_span, spans
                ),
            ));
        }
        if s.end_m.is_none() && s.evaluation_first_span + s.evaluation_spans > spans - 2 {
            return Err(Error::config(
                "simulation.evaluation_spans",
                format!(
                    "window of {} span(s) from span {} ends {} span(s) before the end of the {}-span line: \
                     the default simulation.end_m runs one span past the window, so leave at least 2 \
                     (or give simulation.end_m)",
                    s.evaluation_spans,
                    s.evaluation_first_span,
                    spans - s.evaluation_first_span - s.evaluation_spans,
                    spans
                ),
            ));
        }
        if s.evaluation_first_span == 0 {
            return Err(Error::config(
                "simulation.evaluation_first_span",
                "span 0 holds the start-up transient; use >= 1",
            ));
        }
        check::within(
            "simulation.filter_hz",
            s.filter_hz,
            1e-3,
            0.25 / s.dt_s,
            "Hz",
        )?;
        check::within("simulation.newmark_gamma", s.newmark_gamma, 0.5, 1.0, "-")?;
        let beta_min = 0.25 * (s.newmark_gamma + 0.5).powi(2);
        check::within(
            "simulation.newmark_beta",
            s.newmark_beta,
            beta_min,
            0.5,
            "-",
        )?;
        check::positive("simulation.tolerance_n", s.tolerance_n, "N")?;
        check::within(
            "simulation.max_iterations",
            s.max_iterations as f64,
            1.0,
            1000.0,
            "-",
        )?;
        if let Some(w) = &s.travelling_window {
            w.validate()?;
        }
        self.validate_travel()
    }

    /// Elements of one wire at most [`limits::MAX_WIRE_ELEMENTS`], checked before the mesh is
    /// built (the spans alone are bounded by [`CatenaryConfig::validate`]).
    fn validate_mesh_size(&self) -> Result<()> {
        let elements: f64 = self
            .sections()
            .iter()
            .map(|c| {
                let g = c.geometry();
                let intervals = (g.dropper_count() + g.span_count()) as f64;
                intervals + g.length_m() / self.simulation.element_length_m
            })
            .sum();
        let max = limits::MAX_WIRE_ELEMENTS;
        limits::size(
            "simulation.element_length_m",
            self.simulation.element_length_m,
            "m",
            "wire elements",
            elements,
            max,
        )
    }

    fn validate_travel(&self) -> Result<()> {
        let (start, end) = self.travel_m();
        let g = self.line_geometry();
        let (first, last) = (g.start_m(), g.end_m());
        let last_offset = *self.train.pantograph_offsets_m.last().unwrap_or(&0.0);
        check::within("simulation.start_m", start, first + last_offset, last, "m")?;
        check::within(
            "simulation.end_m",
            end,
            start - last_offset + 1e-9,
            last - 1e-9,
            "m",
        )?;
        self.validate_window_reached(start, end)
    }

    /// Every pantograph passes through some of the evaluation window: otherwise its EN 50318
    /// statistics would be of no sample at all.
    fn validate_window_reached(&self, start: f64, end: f64) -> Result<()> {
        let (a, b) = self.window_m();
        let (key, value) = if end <= a {
            ("simulation.end_m", end)
        } else if start >= b {
            ("simulation.start_m", start)
        } else {
            return Ok(());
        };
        Err(Error::config(
            key,
            format!(
                "{value} m leaves the evaluation window [{a}, {b}] m (simulation.\
                 evaluation_first_span, evaluation_spans) without a sample: the trailing \
                 pantograph must end after {a} m and the leading one start before {b} m"
            ),
        ))
    }

    /// Duration of a run at `speed_m_s`: until the trailing pantograph reaches the end of the
    /// travel ([`Self::travel_m`]), s.
    pub fn run_duration_s(&self, speed_m_s: f64) -> f64 {
        let (start, end) = self.travel_m();
        let last = self.train.pantograph_offsets_m.last().map_or(0.0, |&o| o);
        (end - (start - last)) / speed_m_s
    }

    /// Start position of the leading pantograph and end position of the trailing one, m
    /// (default: the trailing one at the second support, and one span past the window).
    pub fn travel_m(&self) -> (f64, f64) {
        let g = self.line_geometry();
        let last_offset = *self.train.pantograph_offsets_m.last().unwrap_or(&0.0);
        let start = self.simulation.start_m.unwrap_or(g.x_at(1.0) + last_offset);
        let window = self.simulation.evaluation_first_span + self.simulation.evaluation_spans;
        let after = window.min(g.span_count().saturating_sub(1));
        let end = self
            .simulation
            .end_m
            .unwrap_or(g.x_at(window as f64) + g.span_length_m(after));
        (start, end)
    }

    /// Evaluation window along track, m: from the first support of span
    /// `evaluation_first_span` to the last support of the window's last span.
    pub fn window_m(&self) -> (f64, f64) {
        let s = &self.simulation;
        let g = self.line_geometry();
        let first = s.evaluation_first_span;
        (
            g.x_at(first as f64),
            g.x_at((first + s.evaluation_spans) as f64),
        )
    }

    /// Every tension section, `[catenary]` first.
    pub fn sections(&self) -> Vec<&CatenaryConfig> {
        std::iter::once(&self.catenary)
            .chain(&self.line.section)
            .collect()
    }

    /// The geometry of the whole line: its sections' supports, those of an overlap once
    /// ([`LineGeometry::union`]); the section's own for a catenary of one section.
    pub fn line_geometry(&self) -> LineGeometry {
        if self.line.section.is_empty() {
            return self.catenary.geometry();
        }
        let parts: Vec<LineGeometry> = self.sections().iter().map(|c| c.geometry()).collect();
        LineGeometry::union(&parts)
    }

    /// Total uplift force on the lowest pantograph mass at `speed_m_s`, N.
    pub fn uplift_n(&self, speed_m_s: f64) -> f64 {
        let v_kmh = speed_m_s * 3.6;
        self.pantograph.static_uplift_n + self.pantograph.aero_uplift_n_h2_km2 * v_kmh * v_kmh
    }
}

impl CatenaryConfig {
    pub(super) fn validate(&self) -> Result<()> {
        check::positive("catenary.encumbrance_m", self.encumbrance_m, "m")?;
        check::within(
            "catenary.presag_m",
            self.presag_m,
            0.0,
            0.5 * self.encumbrance_m,
            "m",
        )?;
        check::within("catenary.stagger_m", self.stagger_m, -1.0, 1.0, "m")?;
        validate_table("catenary.stagger_profile_m", &self.stagger_profile_m, 1.0)?;
        self.validate_spans()?;
        self.contact_wire.validate("catenary.contact_wire")?;
        self.messenger_wire.validate("catenary.messenger_wire")?;
        self.validate_droppers()?;
        check::positive(
            "catenary.steady_arm.stiffness_n_m",
            self.steady_arm.stiffness_n_m,
            "N/m",
        )?;
        check::non_negative("catenary.steady_arm.mass_kg", self.steady_arm.mass_kg, "kg")?;
        check::positive(
            "catenary.messenger_support.stiffness_n_m",
            self.messenger_support.stiffness_n_m,
            "N/m",
        )?;
        check::non_negative(
            "catenary.messenger_support.mass_kg",
            self.messenger_support.mass_kg,
            "kg",
        )?;
        check::non_negative("catenary.damping.alpha_1_s", self.damping.alpha_1_s, "1/s")?;
        check::non_negative("catenary.damping.beta_s", self.damping.beta_s, "s")?;
        self.validate_defects()
    }

    /// Check `catenary.defects` against this section's geometry.
    pub fn validate_defects(&self) -> Result<()> {
        let g = self.geometry();
        let section = defect_config::Section {
            droppers_in_span: g
                .spans
                .iter()
                .map(|s| s.dropper_positions_m.len())
                .collect(),
            encumbrance_m: g
                .supports
                .iter()
                .map(|s| s.encumbrance_m)
                .fold(f64::INFINITY, f64::min),
            x_m: (g.start_m(), g.end_m()),
        };
        defect_config::validate(&self.defects, &section)
    }

    fn validate_droppers(&self) -> Result<()> {
        let d = &self.droppers;
        check::positive("catenary.droppers.mass_kg_m", d.mass_kg_m, "kg/m")?;
        check::positive("catenary.droppers.ea_n", d.ea_n, "N")?;
        check::non_negative(
            "catenary.droppers.clamp_contact_kg",
            d.clamp_contact_kg,
            "kg",
        )?;
        check::non_negative(
            "catenary.droppers.clamp_messenger_kg",
            d.clamp_messenger_kg,
            "kg",
        )?;
        Ok(())
    }

    /// Transverse wave speed of the contact wire √(T/ρ), m/s.
    pub fn contact_wave_speed_m_s(&self) -> f64 {
        (self.contact_wire.tension_n / self.contact_wire.mass_kg_m).sqrt()
    }
}

impl WireConfig {
    fn validate(&self, path: &str) -> Result<()> {
        check::positive(&format!("{path}.tension_n"), self.tension_n, "N")?;
        check::positive(&format!("{path}.mass_kg_m"), self.mass_kg_m, "kg/m")?;
        check::within(
            &format!("{path}.ea_n"),
            self.ea_n,
            100.0 * self.tension_n,
            f64::MAX,
            "N",
        )?;
        check::non_negative(&format!("{path}.ei_n_m2"), self.ei_n_m2, "N*m^2")?;
        Ok(())
    }
}

impl PantographConfig {
    fn validate(&self) -> Result<()> {
        let n = self.masses_kg.len();
        if n == 0 {
            return Err(Error::config(
                "pantograph.masses_kg",
                "need at least one mass",
            ));
        }
        check::same_length(
            "pantograph.masses_kg",
            n,
            "pantograph.stiffness_n_m",
            self.stiffness_n_m.len(),
        )?;
        check::same_length(
            "pantograph.masses_kg",
            n,
            "pantograph.damping_n_s_m",
            self.damping_n_s_m.len(),
        )?;
        for i in 0..n {
            check::positive(
                &format!("pantograph.masses_kg[{i}]"),
                self.masses_kg[i],
                "kg",
            )?;
            check::non_negative(
                &format!("pantograph.stiffness_n_m[{i}]"),
                self.stiffness_n_m[i],
                "N/m",
            )?;
            check::non_negative(
                &format!("pantograph.damping_n_s_m[{i}]"),
                self.damping_n_s_m[i],
                "N*s/m",
            )?;
        }
        if n > 1 && self.stiffness_n_m[..n - 1].contains(&0.0) {
            return Err(Error::config(
                "pantograph.stiffness_n_m",
                "springs between masses must be > 0 N/m",
            ));
        }
        check::positive("pantograph.static_uplift_n", self.static_uplift_n, "N")?;
        check::non_negative(
            "pantograph.aero_uplift_n_h2_km2",
            self.aero_uplift_n_h2_km2,
            "N*h^2/km^2",
        )?;
        check::within(
            "pantograph.working_width_m",
            self.working_width_m,
            0.01,
            5.0,
            "m",
        )?;
        Ok(())
    }
}

impl IrregularityConfig {
    fn validate(&self) -> Result<()> {
        check::within("irregularity.amplitude_m", self.amplitude_m, -0.1, 0.1, "m")?;
        if let Some(l) = self.wavelength_m {
            check::positive("irregularity.wavelength_m", l, "m")?;
        } else if self.amplitude_m != 0.0 {
            return Err(Error::config(
                "irregularity.wavelength_m",
                "required when amplitude_m is not 0",
            ));
        }
        validate_table("irregularity.profile_m", &self.profile_m, 0.1)
    }
}

/// A `[[x_m, value_m], ...]` table: x increasing, every value within ±`limit_m`.
fn validate_table(path: &str, table: &[[f64; 2]], limit_m: f64) -> Result<()> {
    for (i, w) in table.windows(2).enumerate() {
        if w[1][0].is_nan() || w[1][0] <= w[0][0] {
            return Err(Error::config(
                format!("{path}[{}]", i + 1),
                "x_m must increase",
            ));
        }
    }
    for (i, p) in table.iter().enumerate() {
        check::within(&format!("{path}[{i}][1]"), p[1], -limit_m, limit_m, "m")?;
    }
    Ok(())
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}
