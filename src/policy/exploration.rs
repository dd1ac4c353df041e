//! Exploration for self-supervised collection: a grasp drawn from the heat maps, not their argmax.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The random stream of exploration (apart from the random policy's and the scenes').
const EXPLORATION_STREAM: u64 = 5;

/// Draws grasps from `softmax(ln p / temperature)` over every pixel and rotation bin (the
/// Gumbel-max trick): at temperature 0 the argmax, at 0.1 mostly the top picks with an occasional
/// lower one, at 1 in proportion to the affordance.
pub struct Exploration {
    temperature: f32,
    rng: ChaCha8Rng,
}

impl Exploration {
    pub fn new(temperature: f32, seed: u64) -> Self {
        Self {
            temperature: temperature.max(0.0),
            rng: rng(seed),
        }
    }

    /// Restarts the stream for the bin with scene seed `seed`.
    pub fn begin_bin(&mut self, seed: u64) {
        self.rng = rng(seed);
    }

    /// Scales every affordance by `exp(temperature g)`, g a standard Gumbel draw, so that the
    /// argmax of the result (suppression and all) is the draw.
    pub fn perturb(&mut self, heatmaps: &mut [Vec<f32>]) {
        if self.temperature <= 0.0 {
            return;
        }
        for value in heatmaps.iter_mut().flatten() {
            // u in (0, 1]: -ln(-ln u) is finite.
            let u: f32 = 1.0 - self.rng.random::<f32>();
            let gumbel = -(-u.max(f32::MIN_POSITIVE).ln()).ln();
            *value *= (self.temperature * gumbel).exp();
        }
    }
}

fn rng(seed: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(EXPLORATION_STREAM);
    rng
}

#[cfg(test)]
mod tests {
    use super::*;

    fn argmax(map: &[f32]) -> usize {
        (0..map.len())
            .max_by(|&a, &b| map[a].total_cmp(&map[b]))
            .unwrap()
    }

    #[test]
    fn draws_follow_the_affordance_raised_to_one_over_the_temperature() {
        // Two picks, 0.8 and 0.4: at temperature 1 the first wins 2/3 of the draws, at 0.5 (p^2)
        // 0.64 / (0.64 + 0.16) = 4/5, at 0 always.
        for (temperature, expected) in [(1.0, 2.0 / 3.0), (0.5, 0.8), (0.0, 1.0)] {
            let mut exploration = Exploration::new(temperature, 3);
            let n = 20_000;
            let first = (0..n)
                .filter(|_| {
                    let mut maps = vec![vec![0.8, 0.4]];
                    exploration.perturb(&mut maps);
                    argmax(&maps[0]) == 0
                })
                .count();
            let share = first as f64 / n as f64;
            assert!((share - expected).abs() < 0.015, "T {temperature}: {share}");
        }
    }

    #[test]
    fn same_seed_same_draws() {
        let draw = |seed| {
            let mut e = Exploration::new(0.1, 0);
            e.begin_bin(seed);
            let mut maps = vec![vec![0.5; 64]; 2];
            e.perturb(&mut maps);
            maps
        };
        assert_eq!(draw(7), draw(7));
        assert_ne!(draw(7), draw(8));
    }
}
