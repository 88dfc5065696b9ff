//! Leakage-safe splits: whole groups (a condition, a replicate, a virtual
//! bearing, a recording) go to train, validation or test, so no group
//! straddles two splits; windows of one recording never end up on both
//! sides. Seeded and independent of row order: the same groups, fractions
//! and seed give the same assignment.

use crate::error::DatasetError;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use std::collections::{BTreeMap, BTreeSet};

pub const SPLITS: [&str; 3] = ["train", "validation", "test"];

/// Fractions of the groups for train, validation and test, and the seed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SplitOptions {
    pub fractions: [f64; 3],
    pub seed: u64,
}

impl SplitOptions {
    /// Checks the fractions: each in [0, 1], summing to 1 (to 1e-9).
    pub fn new(fractions: [f64; 3], seed: u64) -> Result<Self, DatasetError> {
        let sum: f64 = fractions.iter().sum();
        if fractions.iter().any(|f| !(0.0..=1.0).contains(f)) || (sum - 1.0).abs() > 1e-9 {
            return Err(DatasetError::Option(format!(
                "--fractions {}: give train, validation and test fractions in [0, 1] summing to 1, such as 0.7,0.15,0.15",
                fractions.map(|f| f.to_string()).join(",")
            )));
        }
        Ok(Self { fractions, seed })
    }
}

/// The group names a user may split by, and the metadata column each
/// means; any other metadata column name is taken as it is.
pub const GROUPINGS: [(&str, &str); 5] = [
    ("condition", "sim_condition_id"),
    ("replicate", "repetition"),
    ("bearing", "bearing_id"),
    ("operating", "operating_condition"),
    ("recording", "recording_id"),
];

/// The metadata column of a grouping name.
pub fn group_column(by: &str) -> &str {
    GROUPINGS
        .iter()
        .find(|(name, _)| *name == by)
        .map_or(by, |(_, column)| column)
}

/// The split of each row, by its group key: the distinct keys, sorted,
/// are shuffled with the seed, then the first `round(f_train * n)` go to
/// train, up to `round((f_train + f_validation) * n)` to validation, the
/// rest to test.
pub fn assign(keys: &[String], options: SplitOptions) -> Vec<&'static str> {
    let mut groups: Vec<&String> = keys.iter().collect::<BTreeSet<_>>().into_iter().collect();
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    for i in (1..groups.len()).rev() {
        let j = ((u128::from(rng.next_u64()) * (i as u128 + 1)) >> 64) as usize;
        groups.swap(i, j);
    }
    let n = groups.len() as f64;
    let [train, validation, _] = options.fractions;
    let ends = [(train * n).round(), ((train + validation) * n).round()];
    let split_of: BTreeMap<&String, &'static str> = groups
        .iter()
        .enumerate()
        .map(|(i, key)| {
            let i = i as f64;
            let split = if i < ends[0] {
                SPLITS[0]
            } else if i < ends[1] {
                SPLITS[1]
            } else {
                SPLITS[2]
            };
            (*key, split)
        })
        .collect();
    keys.iter().map(|k| split_of[k]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys(n: usize, copies: usize) -> Vec<String> {
        (0..n * copies).map(|i| format!("g{}", i % n)).collect()
    }

    #[test]
    fn no_group_straddles_two_splits_and_the_counts_follow_the_fractions() {
        let keys = keys(40, 4);
        let options = SplitOptions::new([0.7, 0.15, 0.15], 1).unwrap();
        let splits = assign(&keys, options);
        let mut of_group: BTreeMap<&str, BTreeSet<&str>> = BTreeMap::new();
        for (k, s) in keys.iter().zip(&splits) {
            of_group.entry(k).or_default().insert(s);
        }
        assert!(of_group.values().all(|s| s.len() == 1), "{of_group:?}");
        let count = |name: &str| of_group.values().filter(|s| s.contains(name)).count();
        assert_eq!(
            [count("train"), count("validation"), count("test")],
            [28, 6, 6]
        );
    }

    #[test]
    fn the_assignment_is_reproducible_and_independent_of_row_order() {
        let keys = keys(20, 3);
        let options = SplitOptions::new([0.6, 0.2, 0.2], 7).unwrap();
        let first = assign(&keys, options);
        assert_eq!(first, assign(&keys, options));
        let mut reversed = keys.clone();
        reversed.reverse();
        let mut again = assign(&reversed, options);
        again.reverse();
        assert_eq!(first, again);
        let other = assign(&keys, SplitOptions { seed: 8, ..options });
        assert_ne!(first, other, "another seed, another shuffle");
    }

    #[test]
    fn fractions_must_sum_to_one() {
        let e = SplitOptions::new([0.7, 0.2, 0.2], 0).unwrap_err();
        assert!(e.to_string().contains("summing to 1"), "{e}");
        assert!(SplitOptions::new([1.0, 0.0, 0.0], 0).is_ok());
    }
}
