//! Non-overlapping windows of a record: `[k L, (k + 1) L)` for every whole
//! window of length `L`; the samples after the last whole window are left
//! out, so every window has the same length.

use std::ops::Range;

/// The sample ranges of the whole windows of `length` samples in a record
/// of `n_samples`; the whole record when `length` is `None`.
pub fn windows(n_samples: usize, length: Option<usize>) -> Vec<Range<usize>> {
    match length {
        None => std::iter::once(0..n_samples).collect(),
        Some(0) => Vec::new(),
        Some(l) => (0..n_samples / l).map(|k| k * l..(k + 1) * l).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_are_whole_contiguous_and_disjoint() {
        assert_eq!(windows(10, Some(4)), [0..4, 4..8]);
        assert_eq!(windows(8, Some(4)), [0..4, 4..8]);
        assert_eq!(windows(3, Some(4)), Vec::<Range<usize>>::new());
        assert_eq!(windows(5, None), std::iter::once(0..5).collect::<Vec<_>>());
    }
}
