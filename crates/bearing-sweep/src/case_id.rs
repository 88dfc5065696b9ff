//! Stable case ids: the first 8 bytes (16 hex digits) of the sha256 of a
//! case's canonical JSON.
//!
//! A case that resolves is identified by its resolved user-unit case file
//! (`ResolvedCase::user`, every default and catalogue value written out, in
//! serde field order), so two spellings of one case (a radius or a width, a
//! value given or left to its default) share an id, and so do the cases of a plan that only differ in fields the
//! case does not use (the radius of a healthy bearing). A case that does not
//! resolve is identified by its unresolved table (keys sorted), with a
//! prefix so the two kinds never collide. Ids depend neither on the order of
//! the plan nor on the spec's other cases, so they can be matched across
//! sweeps.

use bearing_case::CaseFile;
use sha2::{Digest, Sha256};
use std::cell::RefCell;
use std::fmt;
use std::hash::{BuildHasherDefault, Hasher};
use std::str::FromStr;

/// A case's id; shown as 16 lowercase hex digits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct CaseId(pub [u8; 8]);

impl CaseId {
    /// The id of a resolved case.
    pub fn of_resolved(user: &CaseFile) -> CaseId {
        // Each thread writes its cases' JSON into one buffer.
        thread_local! {
            static JSON: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
        }
        JSON.with(|json| {
            let mut json = json.borrow_mut();
            json.clear();
            serde_json::to_writer(&mut *json, user).expect("a case file serializes to JSON");
            Self::of_bytes(&json)
        })
    }

    /// The id of a case table that does not resolve.
    pub fn of_unresolved(value: &toml::Value) -> CaseId {
        let json = serde_json::to_string(value).expect("a TOML value serializes to JSON");
        Self::of_bytes(format!("unresolved:{json}").as_bytes())
    }

    fn of_bytes(bytes: &[u8]) -> CaseId {
        let digest = Sha256::digest(bytes);
        let mut id = [0u8; 8];
        id.copy_from_slice(&digest[..8]);
        CaseId(id)
    }
}

/// Hashes a [`CaseId`] as its first 8 bytes: they are already a
/// cryptographic hash, so a plan's set of ids needs no other.
#[derive(Default)]
pub(crate) struct IdHasher(u64);

impl Hasher for IdHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        // The last 8 bytes written: an id's own, after its length.
        for &b in bytes {
            self.0 = (self.0 << 8) | u64::from(b);
        }
    }
}

pub(crate) type BuildIdHasher = BuildHasherDefault<IdHasher>;

impl fmt::Display for CaseId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for b in self.0 {
            write!(f, "{b:02x}")?;
        }
        Ok(())
    }
}

impl FromStr for CaseId {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || format!("`{s}` is not a case id (16 hex digits)");
        if s.len() != 16 || !s.is_ascii() {
            return Err(bad());
        }
        let mut id = [0u8; 8];
        for (i, byte) in id.iter_mut().enumerate() {
            *byte = u8::from_str_radix(&s[2 * i..2 * i + 2], 16).map_err(|_| bad())?;
        }
        Ok(CaseId(id))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hex_round_trip() {
        let id = CaseId([0x01, 0x23, 0x45, 0x67, 0x89, 0xab, 0xcd, 0xef]);
        assert_eq!(id.to_string(), "0123456789abcdef");
        assert_eq!("0123456789abcdef".parse::<CaseId>(), Ok(id));
        assert!("0123".parse::<CaseId>().is_err());
        assert!("0123456789abcdeg".parse::<CaseId>().is_err());
    }
}
