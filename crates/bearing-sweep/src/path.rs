//! Dotted paths to the fields of a case: `operating.speed_rpm`,
//! `defects[0].width_mm`, `bearing.name`, `model`. A sweep builds each case
//! by setting its axes' values at their paths in the base case's table.

use std::fmt;

/// One step of a path: a table key, or an index into an array.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum Step {
    Key(String),
    Index(usize),
}

/// A parsed field path.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct FieldPath {
    steps: Vec<Step>,
}

impl FieldPath {
    /// Parses `a.b[2].c`; keys are letters, digits, `_` and `-`.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut steps = Vec::new();
        if text.is_empty() {
            return Err("a path must not be empty".into());
        }
        for part in text.split('.') {
            let (key, mut rest) = match part.find('[') {
                Some(at) => (&part[..at], &part[at..]),
                None => (part, ""),
            };
            let valid_key = !key.is_empty()
                && key
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
            if !valid_key {
                return Err(format!(
                    "`{text}` is not a field path: write keys joined by dots, with [i] after an array, as in `defects[0].width_mm`"
                ));
            }
            steps.push(Step::Key(key.to_string()));
            while !rest.is_empty() {
                let close = rest.find(']').filter(|_| rest.starts_with('['));
                let index = close.and_then(|close| rest[1..close].parse::<usize>().ok());
                match (close, index) {
                    (Some(close), Some(index)) => {
                        steps.push(Step::Index(index));
                        rest = &rest[close + 1..];
                    }
                    _ => {
                        return Err(format!(
                            "`{text}`: an index must be a whole number in brackets, as in `defects[0]`"
                        ));
                    }
                }
            }
        }
        Ok(Self { steps })
    }

    /// `defects[index].key`.
    pub(crate) fn defect(index: usize, key: &str) -> Self {
        Self {
            steps: vec![
                Step::Key("defects".into()),
                Step::Index(index),
                Step::Key(key.into()),
            ],
        }
    }

    /// `section.key`.
    pub(crate) fn key_of(section: &str, key: &str) -> Self {
        Self {
            steps: vec![Step::Key(section.into()), Step::Key(key.into())],
        }
    }

    /// Whether this path is `section.key`.
    pub(crate) fn is_key_of(&self, section: &str, key: &str) -> bool {
        matches!(self.steps.as_slice(), [Step::Key(s), Step::Key(k)] if s == section && k == key)
    }

    pub fn steps(&self) -> &[Step] {
        &self.steps
    }

    /// `defects[i]` and the key after it, for a path into a defect.
    pub fn defect_field(&self) -> Option<(usize, Option<&str>)> {
        match self.steps.as_slice() {
            [Step::Key(d), Step::Index(i)] if d == "defects" => Some((*i, None)),
            [Step::Key(d), Step::Index(i), Step::Key(k)] if d == "defects" => {
                Some((*i, Some(k.as_str())))
            }
            _ => None,
        }
    }

    /// Whether this path is `prefix` or lies inside it.
    pub fn starts_with(&self, prefix: &FieldPath) -> bool {
        self.steps.starts_with(&prefix.steps)
    }

    /// Whether this path and `other` set one quantity: one lies inside the
    /// other (`defects[0]` and `defects[0].width_mm`), or they are two
    /// spellings of one field of one table (`width_mm` and `radius_mm` of
    /// one defect, which the case format declares with one core field).
    pub fn overlaps(&self, other: &FieldPath) -> bool {
        if self.starts_with(other) || other.starts_with(self) {
            return true;
        }
        let (Some((Step::Key(a), parent_a)), Some((Step::Key(b), parent_b))) =
            (self.steps.split_last(), other.steps.split_last())
        else {
            return false;
        };
        let section = match parent_a.first() {
            None => "",
            Some(Step::Key(name)) => name.as_str(),
            Some(Step::Index(_)) => return false,
        };
        let core = |key: &str| {
            bearing_case::fields::sections()
                .into_iter()
                .find(|s| s.name == section)
                .and_then(|s| s.fields.into_iter().find(|f| f.key == key))
                .map(|f| f.core)
                .filter(|core| !core.is_empty())
        };
        parent_a == parent_b && core(a).is_some() && core(a) == core(b)
    }

    /// The value at this path, if the table has it.
    pub fn get<'a>(&self, root: &'a toml::Value) -> Option<&'a toml::Value> {
        let mut value = root;
        for step in &self.steps {
            value = match step {
                Step::Key(key) => value.as_table()?.get(key)?,
                Step::Index(index) => value.as_array()?.get(*index)?,
            };
        }
        Some(value)
    }

    /// Sets the value at this path, creating missing tables on the way, and
    /// an array element when the index is the array's length (a new
    /// `[[defects]]` entry, for example).
    pub fn set(&self, root: &mut toml::Value, new: toml::Value) -> Result<(), String> {
        let mut value = root;
        let last = self.steps.len() - 1;
        for (i, step) in self.steps.iter().enumerate() {
            let next_is_index = matches!(self.steps.get(i + 1), Some(Step::Index(_)));
            let fresh = || {
                if next_is_index {
                    toml::Value::Array(Vec::new())
                } else {
                    toml::Value::Table(toml::Table::new())
                }
            };
            value = match step {
                Step::Key(key) => {
                    let table = value
                        .as_table_mut()
                        .ok_or_else(|| format!("`{}` is not a table", self.prefix(i)))?;
                    if i == last {
                        table.insert(key.clone(), new);
                        return Ok(());
                    }
                    table.entry(key.clone()).or_insert_with(fresh)
                }
                Step::Index(index) => {
                    let array = value
                        .as_array_mut()
                        .ok_or_else(|| format!("`{}` is not an array", self.prefix(i)))?;
                    if *index > array.len() {
                        return Err(format!(
                            "`{}[{index}]` does not exist: the base case has {} entries there",
                            self.prefix(i),
                            array.len()
                        ));
                    }
                    if *index == array.len() {
                        array.push(fresh());
                    }
                    if i == last {
                        array[*index] = new;
                        return Ok(());
                    }
                    &mut array[*index]
                }
            };
        }
        Ok(())
    }

    /// Removes the value at this path, if present.
    pub fn remove(&self, root: &mut toml::Value) {
        let Some((Step::Key(key), parent)) = self.steps.split_last() else {
            return;
        };
        let parent = FieldPath {
            steps: parent.to_vec(),
        };
        let mut value = root;
        for step in &parent.steps {
            let next = match step {
                Step::Key(k) => value.as_table_mut().and_then(|t| t.get_mut(k)),
                Step::Index(i) => value.as_array_mut().and_then(|a| a.get_mut(*i)),
            };
            match next {
                Some(next) => value = next,
                None => return,
            }
        }
        if let Some(table) = value.as_table_mut() {
            table.remove(key);
        }
    }

    /// The path made of the first `n` steps, as text.
    fn prefix(&self, n: usize) -> String {
        FieldPath {
            steps: self.steps[..n].to_vec(),
        }
        .to_string()
    }
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, step) in self.steps.iter().enumerate() {
            match step {
                Step::Key(key) if i == 0 => write!(f, "{key}")?,
                Step::Key(key) => write!(f, ".{key}")?,
                Step::Index(index) => write!(f, "[{index}]")?,
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_and_display() {
        for text in [
            "model",
            "operating.speed_rpm",
            "defects[0].width_mm",
            "defects[1]",
        ] {
            assert_eq!(FieldPath::parse(text).unwrap().to_string(), text);
        }
        for bad in ["", "a..b", "defects[x]", "defects[0", "a b", ".a"] {
            assert!(FieldPath::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn set_creates_tables_and_new_entries() {
        let mut root: toml::Value = toml::from_str("[operating]\nspeed_rpm = 1\n").unwrap();
        let p = FieldPath::parse("simulation.record_s").unwrap();
        p.set(&mut root, toml::Value::Float(0.1)).unwrap();
        let d = FieldPath::parse("defects[0].kind").unwrap();
        d.set(&mut root, toml::Value::String("outer".into()))
            .unwrap();
        assert_eq!(p.get(&root), Some(&toml::Value::Float(0.1)));
        assert_eq!(d.get(&root).and_then(|v| v.as_str()), Some("outer"));
        let far = FieldPath::parse("defects[5].kind").unwrap();
        assert!(far.set(&mut root, toml::Value::Integer(1)).is_err());
        FieldPath::parse("operating.speed_rpm")
            .unwrap()
            .remove(&mut root);
        assert!(root["operating"].as_table().unwrap().is_empty());
    }
}
