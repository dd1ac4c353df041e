//! The homework's seeded 90/10 train/test split.

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

/// Seed of the homework split.
pub const SPLIT_SEED: u64 = 0;
/// Share of samples for training.
pub const TRAIN_FRACTION: f64 = 0.9;

/// Indices `0..n` shuffled with `seed` and cut 90/10 (60 samples: 54 train, 6 test).
pub fn train_test_split(n: usize, seed: u64) -> (Vec<usize>, Vec<usize>) {
    let mut indices: Vec<usize> = (0..n).collect();
    indices.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
    let n_train = ((n as f64) * TRAIN_FRACTION).round() as usize;
    let test = indices.split_off(n_train.min(n));
    (indices, test)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sixty_samples_split_54_6_deterministically() {
        let (train, test) = train_test_split(60, SPLIT_SEED);
        assert_eq!((train.len(), test.len()), (54, 6));
        let mut all: Vec<usize> = train.iter().chain(&test).copied().collect();
        all.sort();
        assert_eq!(all, (0..60).collect::<Vec<_>>());
        assert_eq!(train_test_split(60, SPLIT_SEED), (train, test.clone()));
        assert_ne!(train_test_split(60, 1).1, test);
    }
}
