//! Sampling designs over the continuous axes: Latin hypercube and plain
//! random points in the unit cube, from a seeded ChaCha8 stream.
//!
//! Only the raw 64-bit outputs of the generator are used, with the seed
//! expansion, the bounded draws and the shuffle written here: ChaCha8's
//! stream is fixed by its specification, while a library's seeding and
//! distributions may change between versions, and a plan must stay the
//! same plan.

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use sha2::{Digest, Sha256};

/// The generator for a design's `seed`: its 32-byte key is the sha256 of
/// the seed.
fn generator(seed: u64) -> ChaCha8Rng {
    let mut hash = Sha256::new();
    hash.update(b"bearing-sweep design seed");
    hash.update(seed.to_le_bytes());
    ChaCha8Rng::from_seed(hash.finalize().into())
}

/// A uniform draw in `[0, 1)` with 53 random bits.
fn unit(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

/// A uniform integer in `0..n` (Lemire's multiply-shift, with rejection so
/// that it is unbiased).
fn below(rng: &mut ChaCha8Rng, n: u64) -> u64 {
    let threshold = n.wrapping_neg() % n;
    loop {
        let m = u128::from(rng.next_u64()) * u128::from(n);
        if (m as u64) >= threshold {
            return (m >> 64) as u64;
        }
    }
}

/// `samples` points of a Latin hypercube in `[0, 1)^dims`, row-major
/// (`points[s * dims + k]`): along every dimension each of the `samples`
/// strata `[j / samples, (j + 1) / samples)` holds exactly one point.
/// Dimension by dimension, the strata are shuffled (Fisher-Yates) and each
/// point is placed uniformly inside its stratum.
pub fn latin_hypercube(samples: usize, dims: usize, seed: u64) -> Vec<f64> {
    let mut rng = generator(seed);
    let mut points = vec![0.0; samples * dims];
    let mut strata: Vec<u64> = Vec::with_capacity(samples);
    for k in 0..dims {
        strata.clear();
        strata.extend(0..samples as u64);
        for i in (1..samples).rev() {
            let j = below(&mut rng, i as u64 + 1) as usize;
            strata.swap(i, j);
        }
        for (s, &stratum) in strata.iter().enumerate() {
            let x = (stratum as f64 + unit(&mut rng)) / samples as f64;
            // Rounding can reach the stratum's upper edge; keep it inside.
            let upper = (stratum + 1) as f64 / samples as f64;
            points[s * dims + k] = if x < upper {
                x
            } else {
                f64::from_bits(upper.to_bits() - 1)
            };
        }
    }
    points
}

/// `samples` independent uniform points in `[0, 1)^dims`, row-major.
pub fn random_points(samples: usize, dims: usize, seed: u64) -> Vec<f64> {
    let mut rng = generator(seed);
    (0..samples * dims).map(|_| unit(&mut rng)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_stratum_once() {
        let (n, d) = (37, 3);
        let points = latin_hypercube(n, d, 11);
        for k in 0..d {
            let mut hits = vec![0; n];
            for s in 0..n {
                let x = points[s * d + k];
                assert!((0.0..1.0).contains(&x));
                hits[(x * n as f64).floor() as usize] += 1;
            }
            assert!(hits.iter().all(|&h| h == 1), "dimension {k}: {hits:?}");
        }
        assert_eq!(points, latin_hypercube(n, d, 11));
        assert_ne!(points, latin_hypercube(n, d, 12));
    }

    /// The points of a seed are pinned: a plan must not change with a
    /// library update.
    #[test]
    fn points_are_pinned() {
        let points: Vec<String> = latin_hypercube(4, 2, 1)
            .iter()
            .map(|x| format!("{x:.6}"))
            .collect();
        assert_eq!(points, PINNED_LHS);
        let random: Vec<String> = random_points(2, 2, 1)
            .iter()
            .map(|x| format!("{x:.6}"))
            .collect();
        assert_eq!(random, PINNED_RANDOM);
    }

    const PINNED_LHS: [&str; 8] = [
        "0.374484", "0.793626", "0.237856", "0.631692", "0.967168", "0.262278", "0.723520",
        "0.152417",
    ];
    const PINNED_RANDOM: [&str; 4] = ["0.631863", "0.808497", "0.255790", "0.497937"];

    #[test]
    fn bounded_draws_cover_the_range() {
        let mut rng = generator(1);
        let mut seen = [false; 5];
        for _ in 0..200 {
            seen[below(&mut rng, 5) as usize] = true;
        }
        assert!(seen.iter().all(|&s| s));
    }
}
