//! Bearings known by name: those of the public fault data sets (CWRU,
//! Paderborn, XJTU-SY, MFPT) and the seed paper's 6307.
//!
//! The data sets publish ball count, ball and pitch diameters and contact
//! angle. Groove radius ratios, clearance and steel are not published, so
//! every entry assumes the same values (`f_i = f_o = 0.52`, `P_d = 10 um`,
//! `E = 200 GPa`, `nu = 0.3`, those of docs/model.md section 7); a case can
//! override any of them. `is_estimate` marks geometry that is not from a
//! maker's sheet or a data set's documentation.

use crate::geometry::BearingGeometry;

const INCH: f64 = 0.0254;
const MM: f64 = 1e-3;

/// Assumed groove radius ratio for every catalogue bearing.
pub const ASSUMED_GROOVE_RATIO: f64 = 0.52;
/// Assumed diametral clearance for every catalogue bearing (m).
pub const ASSUMED_DIAMETRAL_CLEARANCE: f64 = 10e-6;
/// Assumed elastic modulus of bearing steel (Pa).
pub const ASSUMED_ELASTIC_MODULUS: f64 = 2.0e11;
/// Assumed Poisson ratio of bearing steel.
pub const ASSUMED_POISSON_RATIO: f64 = 0.3;

/// One named bearing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CatalogueEntry {
    /// The name a case file uses.
    pub name: &'static str,
    /// Where the bearing is used and where its geometry comes from.
    pub source: &'static str,
    /// True when the geometry is an estimate, not a maker's sheet.
    pub is_estimate: bool,
    pub ball_count: usize,
    /// m
    pub ball_diameter: f64,
    /// m
    pub pitch_diameter: f64,
    /// rad
    pub contact_angle: f64,
}

impl CatalogueEntry {
    /// The geometry with the catalogue's assumed groove ratios, clearance and
    /// steel.
    pub fn geometry(&self) -> BearingGeometry {
        BearingGeometry {
            ball_count: self.ball_count,
            ball_diameter: self.ball_diameter,
            pitch_diameter: self.pitch_diameter,
            inner_groove_ratio: ASSUMED_GROOVE_RATIO,
            outer_groove_ratio: ASSUMED_GROOVE_RATIO,
            diametral_clearance: ASSUMED_DIAMETRAL_CLEARANCE,
            contact_angle: self.contact_angle,
            elastic_modulus: ASSUMED_ELASTIC_MODULUS,
            poisson_ratio: ASSUMED_POISSON_RATIO,
        }
    }
}

/// Every named bearing, in the order `bearing catalogue` lists them.
pub const CATALOGUE: &[CatalogueEntry] = &[
    CatalogueEntry {
        name: "6205",
        source: "SKF 6205-2RS JEM, CWRU drive end (CWRU bearing data center geometry)",
        is_estimate: false,
        ball_count: 9,
        ball_diameter: 0.3126 * INCH,
        pitch_diameter: 1.537 * INCH,
        contact_angle: 0.0,
    },
    CatalogueEntry {
        name: "6203",
        source: "SKF 6203-2RS JEM, CWRU fan end (CWRU bearing data center geometry)",
        is_estimate: false,
        ball_count: 8,
        ball_diameter: 0.2656 * INCH,
        pitch_diameter: 1.122 * INCH,
        contact_angle: 0.0,
    },
    CatalogueEntry {
        name: "6203-paderborn-fag",
        source: "6203, Paderborn KAt data, FAG bearings (pitch 28.55 mm)",
        is_estimate: false,
        ball_count: 8,
        ball_diameter: 6.75 * MM,
        pitch_diameter: 28.55 * MM,
        contact_angle: 0.0,
    },
    CatalogueEntry {
        name: "6203-paderborn",
        source: "6203, Paderborn KAt data, IBU and MTK bearings (pitch 29.05 mm)",
        is_estimate: false,
        ball_count: 8,
        ball_diameter: 6.75 * MM,
        pitch_diameter: 29.05 * MM,
        contact_angle: 0.0,
    },
    CatalogueEntry {
        name: "uer204",
        source: "LDK UER204, XJTU-SY run-to-failure data set",
        is_estimate: false,
        ball_count: 8,
        ball_diameter: 7.92 * MM,
        pitch_diameter: 34.55 * MM,
        contact_angle: 0.0,
    },
    CatalogueEntry {
        name: "mfpt-nice",
        source: "NICE bearing, MFPT fault data set",
        is_estimate: false,
        ball_count: 8,
        ball_diameter: 0.235 * INCH,
        pitch_diameter: 1.245 * INCH,
        contact_angle: 0.0,
    },
    CatalogueEntry {
        name: "6307",
        source: "SKF 6307, the seed paper's bearing; ball and pitch diameters are estimates, not a maker's sheet",
        is_estimate: true,
        ball_count: 8,
        ball_diameter: 13.494 * MM,
        pitch_diameter: 57.5 * MM,
        contact_angle: 0.0,
    },
];

/// The entry called `name` (case-insensitive; `skf-` prefixes and a
/// `cwru-` prefix are accepted, so `cwru-6205` and `SKF-6205` find `6205`).
pub fn lookup(name: &str) -> Option<&'static CatalogueEntry> {
    let lower = name.trim().to_ascii_lowercase();
    let bare = lower
        .strip_prefix("skf-")
        .or_else(|| lower.strip_prefix("cwru-"))
        .unwrap_or(&lower);
    CATALOGUE.iter().find(|entry| entry.name == bare)
}

/// The names `lookup` knows, for error messages.
pub fn names() -> Vec<&'static str> {
    CATALOGUE.iter().map(|entry| entry.name).collect()
}
