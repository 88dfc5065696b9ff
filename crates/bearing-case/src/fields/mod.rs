//! Every case field, declared once: its key, unit, rule, default, meaning
//! and table column ([`declared`]).
//!
//! The serde structs of [`crate::schema`] parse a file (and say which keys
//! exist); everything else a field is follows from its declaration here:
//! the conversion to SI in [`crate::resolve`], the check of its own value
//! ([`check_fields`]), its column in a results table
//! ([`crate::flatten_user_columns`], [`columns`]) with that column's unit
//! metadata, the user name of a field the core rejects, and its row in the
//! field tables of `docs/case-format.md` ([`markdown`]). Rules that tie a
//! field to others (the balls fit on the pitch circle, a defect is narrower
//! than the gap between two balls) are code in `resolve`, next to the
//! values they need; a field's declaration names them in its rule.
//!
//! A column is in the field's own unit, the one its key ends with, and
//! carries that unit in its `unit` metadata; a field without a unit (a
//! name, an index, a seed) has none.

mod declared;
pub mod markdown;

pub use declared::{
    ACQUISITION, BEARING, DEFECT, ENVELOPE, NOISE, OPERATING, SIMULATION, SOLVER, SUPPORT, SURFACE,
    TOP,
};

use crate::error::FieldError;
use crate::schema::{CaseFile, DefectSpec};
use crate::units::Unit;
use serde::Serialize;

/// One cell of a case's row.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum ColumnValue {
    F64(f64),
    I64(i64),
    Str(String),
}

/// What a field holds, and so the type of its column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Float,
    Int,
    Text,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Float => "float",
            Kind::Int => "integer",
            Kind::Text => "string",
        }
    }
}

/// How a field is read from its section of a case file.
pub enum Read<S: 'static> {
    Float(fn(&S) -> Option<f64>),
    Int(fn(&S) -> Option<u64>),
    Text(fn(&S) -> Option<&str>),
}

/// The rule a field's own value must meet. A number must also be finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    Finite,
    Positive,
    NonNegative,
    /// Above the bound.
    Above(f64),
    /// In `[low, high)`.
    HalfOpen(f64, f64),
    /// In `(low, high)`.
    Open(f64, f64),
    /// A rule on a name, or one that needs other fields: checked where
    /// those are known (in `resolve`, or by the core's `Case::validate`).
    /// The text says what it is.
    Other(&'static str),
}

impl Rule {
    /// The rule in a few words, as the field tables show it.
    pub fn text(self) -> String {
        match self {
            Rule::Finite => "finite".into(),
            Rule::Positive => "positive".into(),
            Rule::NonNegative => "zero or positive".into(),
            Rule::Above(bound) => format!("above {bound}"),
            Rule::HalfOpen(low, high) => format!("in [{low}, {high})"),
            Rule::Open(low, high) => format!("in ({low}, {high})"),
            Rule::Other(text) => text.into(),
        }
    }

    /// Whether a value meets the rule; an `Other` rule is checked elsewhere.
    fn admits(self, x: f64) -> bool {
        x.is_finite()
            && match self {
                Rule::Finite | Rule::Other(_) => true,
                Rule::Positive => x > 0.0,
                Rule::NonNegative => x >= 0.0,
                Rule::Above(bound) => x > bound,
                Rule::HalfOpen(low, high) => (low..high).contains(&x),
                Rule::Open(low, high) => low < x && x < high,
            }
    }

    /// The message of a value that breaks the rule, before "got ...".
    fn message(self) -> String {
        match self {
            Rule::Finite | Rule::Other(_) => "must be a finite number".into(),
            rule => format!("must be {}", rule.text()),
        }
    }
}

/// One case field.
pub struct Field<S: 'static> {
    /// The key in its section (`ball_diameter_mm`).
    pub key: &'static str,
    /// The column of a results table; a defect field's is prefixed by
    /// `defect{i}_`.
    pub column: &'static str,
    pub unit: Unit,
    pub rule: Rule,
    /// The message of a value that breaks the rule, when the rule's own
    /// words are not the clearest ("a load must be zero or positive").
    pub says: Option<&'static str>,
    /// What a file that leaves the key out gets, in words.
    pub default: &'static str,
    /// What the value is, in one line, with its symbol.
    pub meaning: &'static str,
    /// The field's path in the core's `Case::validate` messages (SI), for
    /// naming the user's key when the core rejects a value; empty when the
    /// core has no such field.
    pub core: &'static str,
    pub read: Read<S>,
}

impl<S> Field<S> {
    /// A number in `unit`; its column is its key.
    pub const fn float(key: &'static str, unit: Unit, read: fn(&S) -> Option<f64>) -> Self {
        Self::new(key, unit, Read::Float(read))
    }

    /// A whole number in `unit`.
    pub const fn int(key: &'static str, unit: Unit, read: fn(&S) -> Option<u64>) -> Self {
        Self::new(key, unit, Read::Int(read))
    }

    /// A string.
    pub const fn text(key: &'static str, read: fn(&S) -> Option<&str>) -> Self {
        Self::new(key, crate::units::NONE, Read::Text(read))
    }

    const fn new(key: &'static str, unit: Unit, read: Read<S>) -> Self {
        Field {
            key,
            column: key,
            unit,
            rule: Rule::Other(""),
            says: None,
            default: "",
            meaning: "",
            core: "",
            read,
        }
    }

    pub const fn column(self, column: &'static str) -> Self {
        Field { column, ..self }
    }

    pub const fn rule(self, rule: Rule) -> Self {
        Field { rule, ..self }
    }

    pub const fn says(self, message: &'static str) -> Self {
        Field {
            says: Some(message),
            ..self
        }
    }

    pub const fn default(self, default: &'static str) -> Self {
        Field { default, ..self }
    }

    pub const fn meaning(self, meaning: &'static str) -> Self {
        Field { meaning, ..self }
    }

    pub const fn core(self, core: &'static str) -> Self {
        Field { core, ..self }
    }

    pub fn kind(&self) -> Kind {
        match self.read {
            Read::Float(_) => Kind::Float,
            Read::Int(_) => Kind::Int,
            Read::Text(_) => Kind::Text,
        }
    }

    /// The field's value in `section`, as a table cell; `None` when absent.
    pub fn value(&self, section: &S) -> Option<ColumnValue> {
        match self.read {
            Read::Float(read) => read(section).map(ColumnValue::F64),
            // Counts, indices and seeds above i64::MAX are not expected.
            Read::Int(read) => {
                read(section).map(|v| ColumnValue::I64(i64::try_from(v).unwrap_or(i64::MAX)))
            }
            Read::Text(read) => read(section).map(|s| ColumnValue::Str(s.to_string())),
        }
    }

    /// The field's number in `section`, if it is a number and present.
    fn number(&self, section: &S) -> Option<f64> {
        match self.read {
            Read::Float(read) => read(section),
            Read::Int(read) => read(section).map(|v| v as f64),
            Read::Text(_) => None,
        }
    }

    fn about(&self) -> About {
        About {
            key: self.key,
            column: self.column,
            kind: self.kind(),
            unit: self.unit,
            rule: self.rule,
            default: self.default,
            meaning: self.meaning,
            core: self.core,
        }
    }
}

/// Checks the rule of every field of `fields` present in `section`, in
/// declaration order; `prefix` is the section's path with its dot
/// (`bearing.`, `defects[0].`, empty for the top level).
pub(crate) fn check_fields<S>(
    prefix: &str,
    fields: &[Field<S>],
    section: &S,
) -> Result<(), FieldError> {
    for field in fields {
        let Some(x) = field.number(section) else {
            continue;
        };
        if !field.rule.admits(x) {
            let rule = field
                .says
                .map_or_else(|| field.rule.message(), str::to_string);
            return Err(FieldError::new(
                format!("{prefix}{}", field.key),
                format!("{rule}, got {}", field.unit.show(x)),
            ));
        }
    }
    Ok(())
}

/// A field without its reader: what column lists and docs need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct About {
    pub key: &'static str,
    pub column: &'static str,
    pub kind: Kind,
    pub unit: Unit,
    pub rule: Rule,
    pub default: &'static str,
    pub meaning: &'static str,
    pub core: &'static str,
}

/// A section of the case file and its fields, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// `bearing`, `defects` (`[[defects]]`), or empty for the top level.
    pub name: &'static str,
    pub fields: Vec<About>,
}

impl Section {
    /// Whether the section is `[[defects]]`, whose columns are numbered.
    pub fn is_defects(&self) -> bool {
        self.name == "defects"
    }
}

fn section<S>(name: &'static str, fields: &[Field<S>]) -> Section {
    Section {
        name,
        fields: fields.iter().map(Field::about).collect(),
    }
}

/// Every section, in the order of the file format, of the columns and of
/// `docs/case-format.md`.
pub fn sections() -> Vec<Section> {
    vec![
        section("", TOP),
        section("bearing", BEARING),
        section("operating", OPERATING),
        section("support", SUPPORT),
        section("defects", DEFECT),
        section("simulation", SIMULATION),
        section("solver", SOLVER),
        section("envelope", ENVELOPE),
        section("noise", NOISE),
        section("surface", SURFACE),
        section("acquisition", ACQUISITION),
    ]
}

/// A column of a results table that a case field fills.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub name: String,
    pub kind: Kind,
    pub unit: Unit,
}

/// Every column a case with `defects` `[[defects]]` entries can have, in
/// order; a resolved case has those of its fields that are present.
pub fn columns(defects: usize) -> Vec<Column> {
    let mut out = Vec::new();
    for section in sections() {
        let copies = if section.is_defects() { defects } else { 1 };
        for i in 0..copies {
            for field in &section.fields {
                let name = if section.is_defects() {
                    format!("defect{i}_{}", field.column)
                } else {
                    field.column.to_string()
                };
                out.push(Column {
                    name,
                    kind: field.kind,
                    unit: field.unit,
                });
            }
        }
    }
    out
}

/// The field that fills column `name`, if one does.
pub fn column(name: &str) -> Option<Column> {
    let defects = name
        .strip_prefix("defect")
        .and_then(|rest| rest.split_once('_'))
        .and_then(|(index, _)| index.parse::<usize>().ok())
        .map_or(0, |i| i + 1);
    columns(defects).into_iter().find(|c| c.name == name)
}

/// The columns of one case, in a stable order (the naming rule is in
/// [`declared`] and `docs/case-format.md`). Meant for a file from
/// [`crate::ResolvedCase::user`], where every field is filled in; on a
/// partial file the missing fields are simply absent.
pub fn flatten_user_columns(user: &CaseFile) -> Vec<(String, ColumnValue)> {
    struct Flatten(Vec<(String, ColumnValue)>);
    impl Visit for Flatten {
        fn section<S>(&mut self, defect: Option<usize>, fields: &[Field<S>], s: &S) {
            let prefix = defect.map_or_else(String::new, |i| format!("defect{i}_"));
            for field in fields {
                if let Some(value) = field.value(s) {
                    self.0.push((format!("{prefix}{}", field.column), value));
                }
            }
        }
    }
    let mut out = Flatten(Vec::with_capacity(48));
    walk_user_fields(user, &mut out);
    out.0
}

/// What names the columns of a case file and their types, without them:
/// two files with one signature have the same [`flatten_user_columns`]
/// names and kinds (the signature hashes which fields are present, and how
/// many defects there are). A sweep plan takes the columns of a case only
/// when its signature is new.
pub fn user_columns_signature(user: &CaseFile) -> u64 {
    struct Signature(u64);
    impl Visit for Signature {
        fn section<S>(&mut self, defect: Option<usize>, fields: &[Field<S>], s: &S) {
            // FNV-1a over the section's defect index and presence bits.
            let mut mix = |x: u64| self.0 = (self.0 ^ x).wrapping_mul(0x0100_0000_01b3);
            mix(defect.map_or(u64::MAX, |i| i as u64));
            for (chunk, fields) in fields.chunks(64).enumerate() {
                let mut bits = 0u64;
                for (i, field) in fields.iter().enumerate() {
                    let present = match field.read {
                        Read::Float(read) => read(s).is_some(),
                        Read::Int(read) => read(s).is_some(),
                        Read::Text(read) => read(s).is_some(),
                    };
                    bits |= u64::from(present) << i;
                }
                mix(chunk as u64);
                mix(bits);
            }
        }
    }
    let mut signature = Signature(0xcbf2_9ce4_8422_2325);
    walk_user_fields(user, &mut signature);
    signature.0
}

/// A pass over the sections of a case file.
trait Visit {
    /// One section's fields; `defect` is the `[[defects]]` index of a
    /// defect's.
    fn section<S>(&mut self, defect: Option<usize>, fields: &[Field<S>], s: &S);
}

/// Every section of a case file, in the order of its columns.
fn walk_user_fields(user: &CaseFile, v: &mut impl Visit) {
    v.section(None, TOP, user);
    v.section(None, BEARING, &user.bearing);
    v.section(None, OPERATING, &user.operating);
    v.section(None, SUPPORT, &user.support);
    for (i, defect) in user.defects.iter().enumerate() {
        v.section::<DefectSpec>(Some(i), DEFECT, defect);
    }
    v.section(None, SIMULATION, &user.simulation);
    v.section(None, SOLVER, &user.solver);
    v.section(None, ENVELOPE, &user.envelope);
    v.section(None, NOISE, &user.noise);
    v.section(None, SURFACE, &user.surface);
    v.section(None, ACQUISITION, &user.acquisition);
}

/// The user's path of a field that the core's `Case::validate` names by
/// its SI path (`geometry.ball_diameter`), and whether the core's numbers
/// are in the field's unit. Defect fields: [`defect_key_of_core`].
pub(crate) fn user_path_of_core(core: &str) -> Option<(String, bool)> {
    sections()
        .iter()
        .filter(|section| !section.is_defects())
        .find_map(|section| {
            let field = section
                .fields
                .iter()
                .find(|f| !f.core.is_empty() && f.core == core)?;
            let path = match section.name {
                "" => field.key.to_string(),
                name => format!("{name}.{}", field.key),
            };
            Some((path, field.unit.is_si()))
        })
}

/// The key of the defect field the core names `name` (`width`), and
/// whether the core's numbers are in its unit; the width is `radius_mm`
/// when the defect's width was given as a radius.
pub(crate) fn defect_key_of_core(name: &str, from_radius: bool) -> Option<(&'static str, bool)> {
    let field = DEFECT
        .iter()
        .filter(|f| !f.core.is_empty() && f.core == name)
        .find(|f| (f.key == "radius_mm") == (from_radius && name == "width"))?;
    Some((field.key, field.unit.is_si()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_core_path_names_its_field() {
        for section in sections() {
            for f in section.fields.iter().filter(|f| !f.core.is_empty()) {
                if section.is_defects() {
                    let from_radius = f.key == "radius_mm";
                    assert_eq!(
                        defect_key_of_core(f.core, from_radius),
                        Some((f.key, f.unit.is_si())),
                        "{}",
                        f.core
                    );
                } else {
                    let path = match section.name {
                        "" => f.key.to_string(),
                        name => format!("{name}.{}", f.key),
                    };
                    assert_eq!(
                        user_path_of_core(f.core),
                        Some((path, f.unit.is_si())),
                        "{}",
                        f.core
                    );
                }
            }
        }
        assert_eq!(user_path_of_core("geometry.no_such_field"), None);
    }

    #[test]
    fn a_rule_says_what_it_wants_and_what_it_got() {
        let with_ratio = |ratio| crate::schema::BearingSpec {
            inner_groove_ratio: Some(ratio),
            ..Default::default()
        };
        assert!(check_fields("bearing.", BEARING, &with_ratio(0.52)).is_ok());
        let e = check_fields("bearing.", BEARING, &with_ratio(0.4)).unwrap_err();
        assert_eq!(
            e.to_string(),
            "bearing.inner_groove_ratio: a groove radius ratio must exceed 0.5 (the ball's own), got 0.4"
        );
        let angle = crate::schema::BearingSpec {
            contact_angle_deg: Some(90.0),
            ..Default::default()
        };
        let e = check_fields("bearing.", BEARING, &angle).unwrap_err();
        assert_eq!(e.message, "must be in [0, 90), got 90 deg");
        assert!(!Rule::Positive.admits(f64::NAN));
        assert!(!Rule::Other("checked elsewhere").admits(f64::INFINITY));
        assert!(Rule::Open(0.0, 1.0).admits(0.5) && !Rule::Open(0.0, 1.0).admits(1.0));
    }
}
