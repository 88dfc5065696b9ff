//! The field tables of `docs/case-format.md`, written from the declaration.
//!
//! Each table sits between `<!-- fields: SECTION -->` and
//! `<!-- end fields -->` (`top` for the top-level keys). A test of this
//! crate fails when the document's tables differ from the declaration, and
//! rewrites them when run with `UPDATE_DOCS=1`.

use super::{Section, sections};

/// The marker id of a section: its name, `top` for the top level.
pub fn marker_id(section: &Section) -> &'static str {
    match section.name {
        "" => "top",
        name => name,
    }
}

/// A section's field table: one row a field, in file order.
pub fn table(section: &Section) -> String {
    let mut out = String::from(
        "| key | type | unit | default | rule | column | meaning |\n|---|---|---|---|---|---|---|\n",
    );
    for f in &section.fields {
        let column = if section.is_defects() {
            format!("defect{{i}}_{}", f.column)
        } else {
            f.column.to_string()
        };
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | `{column}` | {} |\n",
            f.key,
            f.kind.name(),
            f.unit.symbol,
            f.default,
            f.rule.text(),
            f.meaning
        ));
    }
    out
}

const END: &str = "<!-- end fields -->";

/// `doc` with every section's table written from the declaration; an error
/// names a section whose markers are missing.
pub fn with_tables(doc: &str) -> Result<String, String> {
    let mut out = doc.to_string();
    for section in sections() {
        let start_marker = format!("<!-- fields: {} -->", marker_id(&section));
        let start = out
            .find(&start_marker)
            .ok_or_else(|| format!("no `{start_marker}` marker"))?
            + start_marker.len();
        let end = out[start..]
            .find(END)
            .map(|at| start + at)
            .ok_or_else(|| format!("no `{END}` after `{start_marker}`"))?;
        out.replace_range(start..end, &format!("\n{}", table(&section)));
    }
    Ok(out)
}
