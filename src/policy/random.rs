//! The random baseline: uniformly random pixels over the tote floor and a random rotation bin.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{Choice, Explanation, Policy, PolicyError, PolicyView};
use crate::geometry::grasp::{ImageGrasp, ROTATION_BINS, bin_angle_deg};

/// Uniform pixels over the tote floor (rows 28-100, columns 18-110) and a uniform bin: the baseline
/// a learned model has to beat.
#[derive(Debug, Clone)]
pub struct RandomPolicy {
    rng: ChaCha8Rng,
}

/// The ChaCha stream the baseline draws from: the simulator spawns a bin's objects from stream 0
/// of the bin's seed, so grasps drawn from that stream would repeat the spawn draws.
const GRASP_STREAM: u64 = 1;

impl RandomPolicy {
    pub fn new(seed: u64) -> Self {
        Self { rng: rng(seed) }
    }
}

fn rng(seed: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(GRASP_STREAM);
    rng
}

impl Policy for RandomPolicy {
    fn name(&self) -> &str {
        "random"
    }

    fn begin_bin(&mut self, seed: u64) {
        self.rng = rng(seed);
    }

    fn choose(&mut self, _view: &PolicyView) -> Result<Option<Choice>, PolicyError> {
        let x = self.rng.random_range(18..=110) as f64;
        let y = self.rng.random_range(28..=100) as f64;
        let angle = bin_angle_deg(self.rng.random_range(0..ROTATION_BINS));
        Ok(Some(Choice {
            grasp: ImageGrasp::new(x, y, angle),
            score: None,
            target_mask: None,
            skipped_picks: 0,
            cleared_depth: None,
            planned: None,
            explanation: Explanation::Grasp,
        }))
    }
}
