//! Spans and supports of their own: the `[[catenary.span]]` and `[[catenary.support]]` tables
//! that describe a line span by span ([`super::line::LineGeometry`] reads them), their checks,
//! and the cut-out of spans i..j of a catenary as a catenary of its own.

use super::config::{CatenaryConfig, Config};
use super::line::{LineGeometry, SAME_SUPPORT_M, SpanGeometry, SupportGeometry};
use crate::check;
use crate::error::{Error, Result};
use crate::limits;
use serde::{Deserialize, Serialize};

/// One span of a line (`[[catenary.span]]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpanConfig {
    /// Span length, m.
    pub length_m: f64,
    /// Dropper positions from the span's first support, m (default `catenary.droppers.positions_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dropper_positions_m: Option<Vec<f64>>,
    /// Contact-wire pre-sag at mid-span, m (default `catenary.presag_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub presag_m: Option<f64>,
}

/// One support of a line (`[[catenary.support]]`, one per support, the two ends included).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct SupportPointConfig {
    /// Contact-wire height at the support above the reference level, m (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height_m: Option<f64>,
    /// Stagger at the support, m (default: `catenary.stagger_m`, alternating ±).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stagger_m: Option<f64>,
    /// Encumbrance at the support, m (default `catenary.encumbrance_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub encumbrance_m: Option<f64>,
}

/// Largest contact-wire height at a support above or below the reference level, m (a line's
/// height changes at level crossings and tunnels by up to about 1 m, EN 50119 5.10).
const MAX_SUPPORT_HEIGHT_M: f64 = 3.0;

/// The further tension sections of a line (`[[line.section]]`), each a catenary table of its
/// own (spans, supports, wires, droppers, defects) placed by its `start_m`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct LineConfig {
    /// The sections after `[catenary]`, in along-track order.
    #[serde(default)]
    pub section: Vec<CatenaryConfig>,
}

impl LineConfig {
    /// `true` for a catenary of one section.
    pub fn is_empty(&self) -> bool {
        self.section.is_empty()
    }
}

/// Fewest spans of an overlap (two sections side by side).
pub const MIN_OVERLAP_SPANS: usize = 2;

impl Config {
    /// Check the further sections: each a valid catenary (errors under `line.section[i]`), the
    /// line's damping, and each overlapping the one before by [`MIN_OVERLAP_SPANS`] spans or
    /// more on the same masts, ending beyond it, and clear of the one before that.
    pub(super) fn validate_line(&self) -> Result<()> {
        if self.line.is_empty() {
            return Ok(());
        }
        let sections = self.sections();
        for (i, c) in self.line.section.iter().enumerate() {
            let path = format!("line.section[{i}]");
            c.validate()
                .map_err(|e| e.renamed(|p| p.replacen("catenary.", &format!("{path}."), 1)))?;
            if c.damping != self.catenary.damping {
                return Err(Error::config(
                    format!("{path}.damping"),
                    "must equal catenary.damping (one Rayleigh damping for the whole line)",
                ));
            }
        }
        let g: Vec<LineGeometry> = sections.iter().map(|c| c.geometry()).collect();
        for k in 1..g.len() {
            let explicit = !sections[k].span.is_empty();
            validate_overlap(
                &g[k - 1],
                &g[k],
                &format!("line.section[{}]", k - 1),
                explicit,
            )?;
            if k >= 2 && g[k].start_m() < g[k - 2].end_m() {
                return Err(Error::config(
                    format!("line.section[{}].start_m", k - 1),
                    "overlaps two sections before it: an overlap joins two sections only",
                ));
            }
        }
        Ok(())
    }
}

impl Config {
    /// This run's line restricted to its spans `first..last` (0-based over the whole line,
    /// [`Config::line_geometry`], `last` excluded), at the same absolute positions: every
    /// tension section cut to the spans it has between those supports
    /// ([`CatenaryConfig::restricted`]); a section with fewer than 3 spans there is left out.
    /// The rest of the run (pantograph, simulation window, ...) is kept as it is.
    pub fn restricted(&self, first: usize, last: usize) -> Result<Config> {
        let all = self.sections();
        let mut cut = Vec::new();
        for (k, i, j) in self.sections_within(first, last)? {
            cut.push(all[k].restricted(i, j)?);
        }
        let mut sections = cut.into_iter();
        let mut out = self.clone();
        out.catenary = sections.next().ok_or_else(|| {
            Error::config(
                "spans",
                format!("{first}..{last} holds no section of 3 spans"),
            )
        })?;
        out.line.section = sections.collect();
        Ok(out)
    }

    /// The sections [`Config::restricted`] keeps of line spans `first..last`, in order: each
    /// section's index in [`Config::sections`] and its own spans `i..j` there.
    pub fn sections_within(&self, first: usize, last: usize) -> Result<Vec<(usize, usize, usize)>> {
        let g = self.line_geometry();
        let n = g.span_count();
        if first >= last || last > n {
            return Err(Error::config(
                "spans",
                format!("{first}..{last} must lie within the line's spans 0..{n}"),
            ));
        }
        let (a, b) = (g.supports[first].x_m, g.supports[last].x_m);
        let mut kept = Vec::new();
        for (k, c) in self.sections().iter().enumerate() {
            let x: Vec<f64> = c.geometry().supports.iter().map(|s| s.x_m).collect();
            let i = x.partition_point(|&x| x < a - SAME_SUPPORT_M);
            let j = x.partition_point(|&x| x <= b + SAME_SUPPORT_M);
            if j >= i + 4 {
                kept.push((k, i, j - 1));
            }
        }
        Ok(kept)
    }
}

/// Section `next` (key path `path`, its spans given as `[[span]]` tables when `explicit`)
/// starts on a support of `previous` at least [`MIN_OVERLAP_SPANS`] spans before its end, its
/// supports there on the same masts, and ends beyond it.
fn validate_overlap(
    previous: &LineGeometry,
    next: &LineGeometry,
    path: &str,
    explicit: bool,
) -> Result<()> {
    let length_key = |span: usize| {
        if explicit {
            format!("{path}.span[{span}].length_m")
        } else {
            format!("{path}.span_length_m")
        }
    };
    let start = next.start_m();
    let spans = previous.span_count();
    let Some(j) = previous
        .support_at(start)
        .filter(|&j| spans - j >= MIN_OVERLAP_SPANS)
    else {
        return Err(Error::config(
            format!("{path}.start_m"),
            format!(
                "is {start} m: a section starts on a support of the one before, at least                  {MIN_OVERLAP_SPANS} spans before its end (supports at {:?} m)",
                previous.supports.iter().map(|s| s.x_m).collect::<Vec<_>>()
            ),
        ));
    };
    for (i, s) in previous.supports[j..].iter().enumerate() {
        let same = next
            .supports
            .get(i)
            .is_some_and(|t| (t.x_m - s.x_m).abs() < SAME_SUPPORT_M);
        if !same {
            return Err(Error::config(
                length_key(i.saturating_sub(1)),
                format!(
                    "the overlap's supports must be the previous section's: support {i} is not at {} m",
                    s.x_m
                ),
            ));
        }
    }
    if next.end_m() <= previous.end_m() + SAME_SUPPORT_M {
        let key = if explicit { "span" } else { "spans" };
        return Err(Error::config(
            format!("{path}.{key}"),
            "a section must end beyond the one before it",
        ));
    }
    Ok(())
}

impl CatenaryConfig {
    /// The line geometry of this section: supports and spans (of a validated section: the
    /// number of spans is bounded by the validation).
    pub fn geometry(&self) -> LineGeometry {
        line_geometry_of(self)
    }

    /// Check the spans: either `spans` and `span_length_m` or `[[catenary.span]]`, then every
    /// span's length and droppers and every support's height, stagger and encumbrance.
    pub(super) fn validate_spans(&self) -> Result<()> {
        if self.span.is_empty() {
            let spans = self.spans.ok_or_else(|| missing("catenary.spans"))?;
            at_least_3_spans("catenary.spans", spans)?;
            let l = self
                .span_length_m
                .ok_or_else(|| missing("catenary.span_length_m"))?;
            // Spans of real lines are 30–80 m; 1 km leaves room for any study and bounds the mesh.
            check::within("catenary.span_length_m", l, 1.0, 1000.0, "m")?;
        } else {
            for key in [
                ("spans", self.spans.is_some()),
                ("span_length_m", self.span_length_m.is_some()),
            ] {
                if key.1 {
                    return Err(Error::config(
                        format!("catenary.{}", key.0),
                        "not used with [[catenary.span]] (each span gives its length_m)",
                    ));
                }
            }
            at_least_3_spans("len(catenary.span)", self.span.len())?;
            for (i, s) in self.span.iter().enumerate() {
                check::within(
                    &format!("catenary.span[{i}].length_m"),
                    s.length_m,
                    1.0,
                    1000.0,
                    "m",
                )?;
            }
        }
        check::within("catenary.start_m", self.start_m, -1e7, 1e7, "m")?;
        self.validate_intervals()?;
        self.validate_supports()?;
        let g = self.geometry();
        for s in 0..g.span_count() {
            let (path, positions) = self.dropper_path(s);
            validate_positions(&path, positions.unwrap_or(&[]), g.span_length_m(s))?;
            if let Some(p) = self.span.get(s).and_then(|t| t.presag_m) {
                let e = g.supports[s]
                    .encumbrance_m
                    .min(g.supports[s + 1].encumbrance_m);
                check::within(
                    &format!("catenary.span[{s}].presag_m"),
                    p,
                    0.0,
                    0.5 * e,
                    "m",
                )?;
            }
        }
        Ok(())
    }

    /// At most [`limits::MAX_WIRE_ELEMENTS`] intervals between key points (one element each
    /// at least), checked before the geometry is built.
    fn validate_intervals(&self) -> Result<()> {
        let common = self.droppers.positions_m.len() + 1;
        let intervals: f64 = match self.spans {
            Some(spans) => spans as f64 * common as f64,
            None => self
                .span
                .iter()
                .map(|s| {
                    s.dropper_positions_m
                        .as_ref()
                        .map_or(common, |p| p.len() + 1) as f64
                })
                .sum(),
        };
        let spans = self.spans.unwrap_or(self.span.len()) as f64;
        let max = limits::MAX_WIRE_ELEMENTS;
        limits::size(
            "catenary.spans",
            spans,
            "-",
            "wire elements",
            intervals,
            max,
        )
    }

    fn validate_supports(&self) -> Result<()> {
        let supports = self.spans.unwrap_or(self.span.len()) + 1;
        if !self.support.is_empty() && self.support.len() != supports {
            return Err(Error::config(
                "catenary.support",
                format!(
                    "has {} entries: give one per support, {supports} (spans + 1), or none",
                    self.support.len()
                ),
            ));
        }
        let h = MAX_SUPPORT_HEIGHT_M;
        for (i, s) in self.support.iter().enumerate() {
            let path = format!("catenary.support[{i}]");
            if let Some(v) = s.height_m {
                check::within(&format!("{path}.height_m"), v, -h, h, "m")?;
            }
            if let Some(v) = s.stagger_m {
                check::within(&format!("{path}.stagger_m"), v, -1.0, 1.0, "m")?;
            }
            if let Some(v) = s.encumbrance_m {
                check::within(&format!("{path}.encumbrance_m"), v, 0.05, 10.0, "m")?;
            }
        }
        Ok(())
    }

    /// The key path of span `s`'s dropper positions and the positions given there.
    pub(super) fn dropper_path(&self, s: usize) -> (String, Option<&[f64]>) {
        match self
            .span
            .get(s)
            .and_then(|t| t.dropper_positions_m.as_deref())
        {
            Some(p) => (format!("catenary.span[{s}].dropper_positions_m"), Some(p)),
            None => (
                "catenary.droppers.positions_m".to_string(),
                Some(&self.droppers.positions_m[..]),
            ),
        }
    }

    /// This section restricted to spans `first..last` (0-based, `last` excluded) as a section
    /// of its own with the same absolute along-track positions: its supports keep their
    /// heights, staggers and encumbrances, its spans their droppers; the defects of those spans
    /// come along (renumbered), the others are left out. The travelling window of a long line
    /// cuts its model out of the line with it.
    pub fn restricted(&self, first: usize, last: usize) -> Result<CatenaryConfig> {
        let g = self.geometry();
        let n = g.span_count();
        if first >= last || last > n || last - first < 3 {
            return Err(Error::config(
                "spans",
                format!("{first}..{last} must be at least 3 spans within 0..{n}"),
            ));
        }
        let mut out = self.clone();
        out.start_m = g.supports[first].x_m;
        let own = |s: usize| self.span.get(s).and_then(|t| t.dropper_positions_m.clone());
        if self.span.is_empty() {
            out.spans = Some(last - first);
        } else {
            out.span = (first..last)
                .map(|s| SpanConfig {
                    length_m: g.span_length_m(s),
                    dropper_positions_m: own(s),
                    presag_m: Some(g.spans[s].presag_m),
                })
                .collect();
        }
        out.support = g.supports[first..=last]
            .iter()
            .map(|s| SupportPointConfig {
                height_m: Some(s.height_m),
                stagger_m: Some(s.stagger_m),
                encumbrance_m: Some(s.encumbrance_m),
            })
            .collect();
        let (a, b) = (g.supports[first].x_m, g.supports[last].x_m);
        out.defects = self
            .defects
            .iter()
            .filter_map(|d| d.within_spans(first, last, a, b))
            .collect();
        Ok(out)
    }
}

/// Dropper positions of a span: at least 2, increasing within (0, span length).
fn validate_positions(path: &str, positions: &[f64], length_m: f64) -> Result<()> {
    if positions.len() < 2 {
        return Err(Error::config(path, "need at least 2 droppers per span"));
    }
    let mut previous = 0.0;
    for (i, &x) in positions.iter().enumerate() {
        if !x.is_finite() || x <= previous || x >= length_m {
            return Err(Error::out_of_range(
                format!("{path}[{i}]"),
                x,
                format!("({previous}, {length_m})"),
                "m",
            ));
        }
        previous = x;
    }
    Ok(())
}

/// A section has 3 spans at least (its two end spans hold the anchors' boundary layers).
fn at_least_3_spans(path: &str, spans: usize) -> Result<()> {
    if spans < 3 {
        return Err(Error::out_of_range(path, spans as f64, "[3, inf)", "-"));
    }
    Ok(())
}

fn missing(path: &str) -> Error {
    Error::config(
        path,
        "missing field (give it, or the spans as [[catenary.span]])",
    )
}

/// The geometry a catenary section describes (missing values read as 0; the number of
/// spans is bounded only once the section is validated).
fn line_geometry_of(cat: &CatenaryConfig) -> LineGeometry {
    let uniform_span_m = cat
        .span
        .is_empty()
        .then(|| cat.span_length_m.unwrap_or(0.0));
    let spans: Vec<SpanGeometry> = if cat.span.is_empty() {
        let span = SpanGeometry {
            dropper_positions_m: cat.droppers.positions_m.clone(),
            presag_m: cat.presag_m,
        };
        vec![span; cat.spans.unwrap_or(0)]
    } else {
        cat.span
            .iter()
            .map(|s| SpanGeometry {
                dropper_positions_m: s
                    .dropper_positions_m
                    .clone()
                    .unwrap_or_else(|| cat.droppers.positions_m.clone()),
                presag_m: s.presag_m.unwrap_or(cat.presag_m),
            })
            .collect()
    };
    let x_m = support_positions_m(cat, uniform_span_m);
    let supports = x_m
        .iter()
        .enumerate()
        .map(|(s, &x)| {
            let given = cat.support.get(s);
            let design_stagger = if s % 2 == 0 {
                cat.stagger_m
            } else {
                -cat.stagger_m
            };
            SupportGeometry {
                x_m: x,
                height_m: given.and_then(|g| g.height_m).unwrap_or(0.0),
                stagger_m: given.and_then(|g| g.stagger_m).unwrap_or(design_stagger),
                encumbrance_m: given
                    .and_then(|g| g.encumbrance_m)
                    .unwrap_or(cat.encumbrance_m),
            }
        })
        .collect();
    LineGeometry::new(supports, spans, uniform_span_m)
}

/// Support positions: `start + s·L` for equal spans, the running sum of the span lengths else.
fn support_positions_m(cat: &CatenaryConfig, uniform_span_m: Option<f64>) -> Vec<f64> {
    match uniform_span_m {
        Some(l) => (0..=cat.spans.unwrap_or(0))
            .map(|s| cat.start_m + s as f64 * l)
            .collect(),
        None => {
            let mut x = vec![cat.start_m];
            for s in &cat.span {
                x.push(x[x.len() - 1] + s.length_m);
            }
            x
        }
    }
}
