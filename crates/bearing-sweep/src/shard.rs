//! Shards: the part of a plan one process runs.

use std::fmt;
use std::str::FromStr;

/// Which part of the plan a process runs: case `i` belongs to shard
/// `i mod count`, so every shard gets a share of every region of the plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

impl Shard {
    /// The whole plan.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    pub fn contains(&self, case_index: u64) -> bool {
        case_index % self.count == self.index
    }

    pub fn is_all(&self) -> bool {
        self.count == 1
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_all() {
            write!(f, "all")
        } else {
            write!(f, "{}/{}", self.index, self.count)
        }
    }
}

impl FromStr for Shard {
    type Err = String;

    /// `K/N` with `0 <= K < N`; `all` is the whole plan.
    fn from_str(s: &str) -> Result<Self, String> {
        if s == "all" {
            return Ok(Shard::ALL);
        }
        let parsed = s.split_once('/').and_then(|(k, n)| {
            Some((k.trim().parse::<u64>().ok()?, n.trim().parse::<u64>().ok()?))
        });
        match parsed {
            Some((_, 0)) => Err(format!("`{s}`: the number of shards N must be at least 1")),
            Some((index, count)) if index < count => Ok(Shard { index, count }),
            Some((index, count)) => Err(format!(
                "`{s}`: shard K = {index} does not exist; with N = {count} shards K is 0 to {}",
                count - 1
            )),
            None => Err(format!("`{s}` is not K/N, such as 0/4")),
        }
    }
}
