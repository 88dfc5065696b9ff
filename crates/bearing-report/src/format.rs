//! Tables as Markdown and CSV from one description, so that the two copies
//! cannot disagree: a cell holds the SI value, Markdown shows it scaled and
//! rounded, CSV writes it in full.

use crate::summary::Ratio;

/// Four significant digits; scientific notation outside [1e-3, 1e6).
pub fn number(x: f64) -> String {
    significant(x, 4)
}

pub fn significant(x: f64, digits: usize) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    if !x.is_finite() {
        return x.to_string();
    }
    let magnitude = x.abs().log10().floor() as i32;
    if (-3..6).contains(&magnitude) {
        let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{:.*e}", digits - 1, x)
    }
}

/// A parameter value as a person writes it: `0.8`, `3000`, `1e-5`
/// (the shortest form after rounding to 12 significant digits, so
/// `0.1 + 0.2` shows as `0.3`).
pub fn plain(x: f64) -> String {
    let rounded: f64 = format!("{x:.11e}").parse().unwrap_or(x);
    format!("{rounded}")
}

/// An axis tick: [`plain`] after rounding to 6 significant digits, so
/// that `0.30000001` shows as `0.3`.
pub fn tick(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return plain(x);
    }
    let rounded: f64 = format!("{x:.5e}").parse().unwrap_or(x);
    if rounded.abs() >= 1e6 || rounded.abs() < 1e-4 {
        format!("{rounded:e}")
    } else {
        plain(rounded)
    }
}

/// What a ratio cell says when there is no number.
pub const ROUND_OFF: &str = "n/a (healthy at round-off)";
pub const NO_HEALTHY: &str = "— (no healthy case)";
/// A ratio of two tables' values where one of them is under the floor.
pub const AT_ROUND_OFF: &str = "n/a (at round-off)";

/// One cell.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    Text(String),
    /// An SI value shown multiplied by `scale`.
    Num {
        value: f64,
        scale: f64,
    },
    /// A dimensionless ratio, shown with 3 significant digits.
    Ratio(Ratio),
    /// A ratio between two values of which one is under the round-off
    /// floor: [`AT_ROUND_OFF`].
    AtRoundOff,
    Empty,
}

impl Cell {
    pub fn text(s: impl Into<String>) -> Cell {
        Cell::Text(s.into())
    }

    pub fn num(value: Option<f64>, scale: f64) -> Cell {
        value.map_or(Cell::Empty, |value| Cell::Num { value, scale })
    }

    fn markdown(&self) -> String {
        match self {
            Cell::Text(s) => s.replace('|', "\\|").replace('\n', " "),
            Cell::Num { value, scale } => number(value * scale),
            Cell::Ratio(Ratio::Value(r)) => significant(*r, 3),
            Cell::Ratio(Ratio::HealthyAtRoundOff) => ROUND_OFF.to_string(),
            Cell::Ratio(Ratio::NoHealthy) => NO_HEALTHY.to_string(),
            Cell::AtRoundOff => AT_ROUND_OFF.to_string(),
            Cell::Ratio(Ratio::NoData) | Cell::Empty => "—".to_string(),
        }
    }

    fn csv(&self) -> String {
        match self {
            Cell::Text(s) => s.clone(),
            Cell::Num { value, .. } => format!("{value:e}"),
            Cell::Ratio(Ratio::Value(r)) => format!("{r:e}"),
            Cell::Ratio(Ratio::HealthyAtRoundOff) => "n/a-healthy-at-round-off".to_string(),
            Cell::AtRoundOff => "n/a-at-round-off".to_string(),
            Cell::Ratio(Ratio::NoHealthy | Ratio::NoData) | Cell::Empty => String::new(),
        }
    }
}

/// A column heading: the Markdown one for people (with display units), the
/// CSV one for programs (the table's column name, SI units).
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    pub markdown: String,
    pub csv: String,
}

impl Header {
    pub fn new(markdown: impl Into<String>, csv: impl Into<String>) -> Header {
        Header {
            markdown: markdown.into(),
            csv: csv.into(),
        }
    }

    pub fn same(name: impl Into<String>) -> Header {
        let name = name.into();
        Header::new(name.clone(), name)
    }
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct TextTable {
    pub headers: Vec<Header>,
    pub rows: Vec<Vec<Cell>>,
}

impl TextTable {
    pub fn new(headers: Vec<Header>) -> TextTable {
        TextTable {
            headers,
            rows: Vec::new(),
        }
    }

    pub fn push(&mut self, row: Vec<Cell>) {
        debug_assert_eq!(row.len(), self.headers.len());
        self.rows.push(row);
    }

    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    pub fn markdown(&self) -> String {
        let mut out = String::new();
        let line = |cells: Vec<String>| format!("| {} |\n", cells.join(" | "));
        out += &line(self.headers.iter().map(|h| h.markdown.clone()).collect());
        out += &line(self.headers.iter().map(|_| "---".to_string()).collect());
        for row in &self.rows {
            out += &line(row.iter().map(Cell::markdown).collect());
        }
        out
    }

    pub fn csv(&self) -> String {
        let mut out = String::new();
        let line = |cells: Vec<String>| {
            let quoted: Vec<String> = cells.iter().map(|c| csv_field(c)).collect();
            quoted.join(",") + "\n"
        };
        out += &line(self.headers.iter().map(|h| h.csv.clone()).collect());
        for row in &self.rows {
            out += &line(row.iter().map(Cell::csv).collect());
        }
        out
    }
}

/// RFC 4180 quoting.
fn csv_field(field: &str) -> String {
    if field.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", field.replace('"', "\"\""))
    } else {
        field.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_four_significant_digits() {
        assert_eq!(number(54.77), "54.77");
        assert_eq!(number(1163.0), "1163");
        assert_eq!(number(0.012), "0.01200");
        assert_eq!(number(1.5e-8), "1.500e-8");
        assert_eq!(number(0.0), "0");
        assert_eq!(number(-2.5), "-2.500");
        assert_eq!(plain(0.1 + 0.2), "0.3");
        assert_eq!(plain(3000.0), "3000");
    }

    #[test]
    fn csv_quotes_what_needs_it() {
        let mut t = TextTable::new(vec![Header::same("a"), Header::same("b")]);
        t.push(vec![Cell::text("x, \"y\""), Cell::num(Some(1.5e-3), 1e3)]);
        assert_eq!(t.csv(), "a,b\n\"x, \"\"y\"\"\",1.5e-3\n");
        assert_eq!(
            t.markdown(),
            "| a | b |\n| --- | --- |\n| x, \"y\" | 1.500 |\n"
        );
    }
}
