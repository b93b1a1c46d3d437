//! Contact-wire alloys and pantograph-strip materials, each value with its source.
//!
//! Sources and tags follow `shared/reference/materials-and-grid.md` (§1.4, §2, §3.4): `[src]` a
//! value read in a source, `[memory]` a literature value not confirmed by a source found, to be
//! treated as a placeholder. The paper's own Table 7 (hardness of its nine alloys) is not
//! available; the nine-alloy table below is the reconstruction of §1.4 of those notes.
//!
//! Eq. 9's H is the hardness of the softer member *in the heated spot*, which is not the
//! as-delivered hardness of a hard-drawn wire: [`HardnessBasis`] says which one a table uses
//! (docs/model.md, "Hardness basis").

use crate::error::{Error, Result};

/// Boiling point of copper, 2835 K (2562 °C), CRC Handbook [memory]. All alloys below are
/// ≥ 98.8 % Cu, so their boiling point is taken as copper's.
pub const COPPER_BOILING_K: f64 = 2835.0;

/// The paper's hardness of its study wire, 360 MPa (section 4.1, Figure 13).
pub const PAPER_HARDNESS_PA: f64 = 360e6;

/// The alloy whose hard-drawn hardness the paper's 360 MPa is taken to correspond to in the
/// [`HardnessBasis::PaperScaled`] basis: hard-drawn Cu-ETP, temper H110 (≥ 110 HV) [src].
pub const REFERENCE_ALLOY: &str = "cu-etp";

/// Which hardness eq. 9's H takes for an alloy given by its hard-drawn Vickers hardness HV.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum HardnessBasis {
    /// The paper's 360 MPa scaled by the alloy's hard-drawn hardness relative to the reference
    /// alloy's (hard-drawn Cu-ETP, 110 HV): H = 360 MPa · HV / 110. Keeps the paper's magnitude
    /// for the heated, softened spot and the alloys' hardness ratios.
    #[default]
    PaperScaled,
    /// The as-delivered hard-drawn Vickers hardness, H = 9.807 MPa · HV (cold wire).
    HardDrawn,
}

impl HardnessBasis {
    /// Every basis, the default first.
    pub const ALL: [HardnessBasis; 2] = [HardnessBasis::PaperScaled, HardnessBasis::HardDrawn];

    /// The name used in the API (`paper-scaled`, `hard-drawn`).
    pub fn name(self) -> &'static str {
        match self {
            HardnessBasis::PaperScaled => "paper-scaled",
            HardnessBasis::HardDrawn => "hard-drawn",
        }
    }

    /// The basis called `name` (case-insensitive), or an error listing the known ones.
    pub fn parse(name: &str) -> Result<HardnessBasis> {
        find_by_name(Self::ALL.to_vec(), name, "hardness basis", |b| b.name())
    }

    /// H in Pa of an alloy of hard-drawn Vickers hardness `vickers_hv` on this basis.
    pub fn hardness_pa(self, vickers_hv: f64) -> f64 {
        match self {
            HardnessBasis::PaperScaled => PAPER_HARDNESS_PA * vickers_hv / REFERENCE_VICKERS_HV,
            HardnessBasis::HardDrawn => hv(vickers_hv),
        }
    }
}

/// Hard-drawn Vickers hardness of the reference alloy [`REFERENCE_ALLOY`] (H110 temper) [src].
const REFERENCE_VICKERS_HV: f64 = 110.0;

/// A contact-wire material: what eq. 9 and the spark criterion need, plus provenance.
#[derive(Clone, Debug, PartialEq)]
pub struct WireMaterial {
    /// Short name used in the API (`cumg0.5`).
    pub name: String,
    /// Alloy family (Cu-Ag, Cu-Sn, ...).
    pub family: String,
    /// Hardness H of the softer member of the contact in the heated spot, Pa (eq. 7), on
    /// `hardness_basis`.
    pub hardness_pa: f64,
    /// Hard-drawn Vickers hardness HV of an alloy; `None` for a material given by its H (the
    /// paper's study wire and rig), whose H is the same on every basis.
    pub vickers_hv: Option<f64>,
    /// The basis `hardness_pa` is on; `None` when the material is given by its H.
    pub hardness_basis: Option<HardnessBasis>,
    /// Electrical resistivity ρ2 at 20 °C, Ω·m.
    pub resistivity_ohm_m: f64,
    /// Boiling point θG, K: the spot temperature that vaporises the a-spot.
    pub boiling_k: f64,
    /// Solidus (start of melting), K.
    pub solidus_k: f64,
    /// Where the numbers come from.
    pub source: String,
}

/// A pantograph contact-strip material.
#[derive(Clone, Debug, PartialEq)]
pub struct StripMaterial {
    /// Short name used in the API.
    pub name: String,
    /// Electrical resistivity ρ1, Ω·m.
    pub resistivity_ohm_m: f64,
    /// Where the numbers come from.
    pub source: String,
}

fn iacs(percent: f64) -> f64 {
    1.7241e-8 / (percent / 100.0)
}

fn hv(vickers: f64) -> f64 {
    9.807e6 * vickers
}

fn c_to_k(celsius: f64) -> f64 {
    celsius + 273.15
}

/// How a table row gives its hardness: an H in Pa (the paper's materials) or a hard-drawn HV.
enum Hardness {
    Given(f64),
    Vickers(f64),
}

fn wire(
    name: &str,
    family: &str,
    hardness: Hardness,
    rho: f64,
    solidus_c: f64,
    source: &str,
    basis: HardnessBasis,
) -> WireMaterial {
    let (hardness_pa, vickers_hv, hardness_basis) = match hardness {
        Hardness::Given(h) => (h, None, None),
        Hardness::Vickers(v) => (basis.hardness_pa(v), Some(v), Some(basis)),
    };
    WireMaterial {
        name: name.into(),
        family: family.into(),
        hardness_pa,
        vickers_hv,
        hardness_basis,
        resistivity_ohm_m: rho,
        boiling_k: COPPER_BOILING_K,
        solidus_k: c_to_k(solidus_c),
        source: source.into(),
    }
}

/// The built-in contact-wire table on the default hardness basis.
pub fn wire_materials() -> Vec<WireMaterial> {
    wire_materials_on(HardnessBasis::default())
}

/// The built-in contact-wire table with the alloys' H on `basis`.
pub fn wire_materials_on(basis: HardnessBasis) -> Vec<WireMaterial> {
    use Hardness::{Given, Vickers};
    let rep = "reference notes §1.4: %IACS and UTS [src], representative hard-drawn HV [memory]";
    let w = |name, family, h, rho, solidus_c, source| {
        wire(name, family, h, rho, solidus_c, source, basis)
    };
    vec![
        w(
            "paper",
            "Cu (paper studies)",
            Given(PAPER_HARDNESS_PA),
            2.39e-8,
            1083.0,
            "seed paper §4: H = 360 MPa (studies), ρ2 = 2.39e-8 Ω·m (Table 8)",
        ),
        w(
            "rig",
            "Cu (verification rig)",
            Given(359e6),
            2.39e-8,
            1083.0,
            "seed paper Table 8: H = 359 MPa, ρ2 = 2.39e-8 Ω·m",
        ),
        w(
            REFERENCE_ALLOY,
            "Cu",
            Vickers(REFERENCE_VICKERS_HV),
            iacs(97.5),
            1083.0,
            "H110 temper ≥ 110 HV [src]",
        ),
        w("cuag0.1", "Cu-Ag", Vickers(105.0), iacs(97.5), 1082.0, rep),
        w(
            "cuag0.1-hs",
            "Cu-Ag",
            Vickers(115.0),
            iacs(97.0),
            1082.0,
            rep,
        ),
        w("cusn0.2", "Cu-Sn", Vickers(120.0), iacs(75.0), 1070.0, rep),
        w("cusn0.4", "Cu-Sn", Vickers(135.0), iacs(68.0), 1065.0, rep),
        w("cucd0.7", "Cu-Cd", Vickers(125.0), iacs(86.0), 1040.0, rep),
        w("cumg0.2", "Cu-Mg", Vickers(130.0), iacs(70.0), 1050.0, rep),
        w("cumg0.5", "Cu-Mg", Vickers(150.0), iacs(62.0), 1050.0, rep),
        w("cuzr0.15", "Cu-Zr", Vickers(115.0), iacs(93.0), 1030.0, rep),
        w(
            "cucr1zr",
            "Cu-Cr-Zr",
            Vickers(160.0),
            iacs(80.0),
            1020.0,
            "HB 125–155 [src]; grade [memory]",
        ),
    ]
}

/// The built-in strip table.
pub fn strip_materials() -> Vec<StripMaterial> {
    let strip = |name: &str, rho: f64, source: &str| StripMaterial {
        name: name.into(),
        resistivity_ohm_m: rho,
        source: source.into(),
    };
    vec![
        strip(
            "metal-impregnated-carbon",
            7e-6,
            "seed paper Table 8: ρ1 = 7e-6 Ω·m",
        ),
        strip(
            "pure-carbon",
            33e-6,
            "Tu et al., Mater. Sci. Technol. (AR129 grade) [src]",
        ),
        strip(
            "cf-cu-carbon",
            10.16e-6,
            "Tu et al., Cf/Cu–C fabric composite [src]",
        ),
        strip(
            "cu-pi-composite",
            3.3e-6,
            "Liu et al., Min. Metall. Eng. 27(2) 2007 [src]",
        ),
        strip(
            "cu-powder-metallurgy",
            0.4e-6,
            "derived from Materials Review 2005(11) [src]",
        ),
    ]
}

/// Look up a contact-wire material by name (case-insensitive), on the default hardness basis.
pub fn wire_material(name: &str) -> Result<WireMaterial> {
    wire_material_on(name, HardnessBasis::default())
}

/// Look up a contact-wire material by name (case-insensitive), its H on `basis`.
pub fn wire_material_on(name: &str, basis: HardnessBasis) -> Result<WireMaterial> {
    find_by_name(
        wire_materials_on(basis),
        name,
        "contact-wire material",
        |m| &m.name,
    )
}

/// Look up a strip material by name (case-insensitive).
pub fn strip_material(name: &str) -> Result<StripMaterial> {
    find_by_name(strip_materials(), name, "strip material", |m| &m.name)
}

/// The entry of `table` called `name`, or an error listing the known names.
fn find_by_name<T>(table: Vec<T>, name: &str, kind: &str, name_of: fn(&T) -> &str) -> Result<T> {
    let known = table.iter().map(name_of).collect::<Vec<_>>().join(", ");
    table
        .into_iter()
        .find(|m| name_of(m).eq_ignore_ascii_case(name))
        .ok_or(Error::UnknownMaterial {
            kind: kind.into(),
            name: name.into(),
            known,
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_match_reference_table() {
        // Reference notes §1.4: CuMg0.5 HV 150 → 1471 MPa, 62 %IACS → 2.781e-8 Ω·m.
        let m = wire_material_on("CuMg0.5", HardnessBasis::HardDrawn).unwrap();
        assert!((m.hardness_pa - 1471e6).abs() < 0.5e6);
        assert!((m.resistivity_ohm_m - 2.781e-8).abs() < 0.001e-8);
    }

    #[test]
    fn paper_scaled_basis_is_360_mpa_times_the_vickers_ratio() {
        // 360 MPa · 150 HV / 110 HV = 490.909 MPa for CuMg0.5; the reference alloy gets 360 MPa.
        let m = wire_material("cumg0.5").unwrap();
        assert_eq!(m.hardness_basis, Some(HardnessBasis::PaperScaled));
        assert!((m.hardness_pa - 490.909e6).abs() < 1e3, "{}", m.hardness_pa);
        let reference = wire_material(REFERENCE_ALLOY).unwrap();
        assert_eq!(reference.hardness_pa, PAPER_HARDNESS_PA);
        // Every alloy: the two bases differ by the one factor 360 / (9.807 · 110) = 0.333713.
        let hard = wire_materials_on(HardnessBasis::HardDrawn);
        for (s, h) in wire_materials().iter().zip(&hard) {
            let ratio = s.hardness_pa / h.hardness_pa;
            match s.vickers_hv {
                Some(_) => assert!((ratio - 0.333713).abs() < 1e-6, "{}: {ratio}", s.name),
                None => assert_eq!(ratio, 1.0, "{}", s.name),
            }
        }
    }

    #[test]
    fn bases_parse_by_name() {
        for b in HardnessBasis::ALL {
            assert_eq!(HardnessBasis::parse(&b.name().to_uppercase()).unwrap(), b);
        }
        let e = HardnessBasis::parse("annealed").unwrap_err().to_string();
        assert!(
            e.contains("hardness basis 'annealed'") && e.contains("hard-drawn"),
            "{e}"
        );
    }

    #[test]
    fn unknown_names_are_errors_listing_the_known_ones() {
        let e = wire_material("unobtainium").unwrap_err().to_string();
        assert!(e.contains("unobtainium") && e.contains("cumg0.5"), "{e}");
        assert!(strip_material("nope").is_err());
    }
}
