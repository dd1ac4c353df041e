//! Who chooses the grasps: one [`Policy`] trait for the oracle, the random baseline and the trained
//! networks, and [`PolicySpec`], a policy as the command line names it.

mod exploration;
mod failure_memory;
mod learned;
mod oracle;
pub mod oracle_planner;
mod random;
mod spec;
mod surface_centring;

use image::RgbImage;

pub use exploration::Exploration;
pub use failure_memory::{FailureMemory, PATCH_RADIUS_PX, UNCHANGED_DEPTH_M};
pub use learned::{LearnedPolicy, MAX_SKIPPED_PICKS};
pub use oracle::OraclePolicy;
pub use random::RandomPolicy;
pub use spec::{PolicySpec, PolicySpecError};

use crate::evaluation::attempt::AttemptRecord;
use crate::geometry::camera::Camera;
use crate::geometry::grasp::ImageGrasp;
use crate::geometry::observation::Observation;
use crate::learning::model::predict::{AffordancePrediction, action_visualisation};
use crate::policy::oracle_planner::Candidate;
use crate::sim::Sim;
use crate::sim::task::Task;

/// What a policy sees before an attempt.
pub struct PolicyView<'a> {
    pub observation: &'a Observation,
    pub camera: &'a Camera,
    /// The simulator as the attempt starts. Learned policies ask it only about the robot (can the arm
    /// reach a grasp); the oracle also reads ground truth through the observation's mask.
    pub sim: &'a Sim,
    /// The attempts made so far on this bin (or scene), oldest first.
    pub history: &'a [AttemptRecord],
}

impl PolicyView<'_> {
    /// The image grasps of the last `k` attempts, oldest first (what failure suppression suppresses).
    pub fn recent_grasps(&self, k: usize) -> Vec<ImageGrasp> {
        let h = self.history;
        h[h.len().saturating_sub(k)..]
            .iter()
            .map(|r| r.image_grasp)
            .collect()
    }
}

/// Why a policy chose its grasp.
#[derive(Debug, Clone)]
pub enum Explanation {
    /// Nothing beyond the grasp (the random baseline, action regression).
    Grasp,
    /// The affordance model's 8 heat maps and rotated observations.
    Heatmaps(Box<AffordancePrediction>),
    /// The oracle's candidates on the object it aimed at, best first, and which one it took.
    Candidates { list: Vec<Candidate>, taken: usize },
}

/// A policy's choice for one attempt.
pub struct Choice {
    pub grasp: ImageGrasp,
    /// The policy's own score of the grasp (the affordance), when it has one.
    pub score: Option<f32>,
    /// The mask id of the object the policy aimed at, when it knows (the oracle).
    pub target_mask: Option<u32>,
    /// Better-scored picks passed over first because the arm could not make them.
    pub skipped_picks: usize,
    /// The learned policies' clearance check: `Some(true)` when the pick is on an object, clears
    /// what the depth image shows and the arm can make it; `Some(false)` when none of the best
    /// picks did and it was taken with the reach check alone; `None` when the policy does not check.
    pub cleared_depth: Option<bool>,
    pub explanation: Explanation,
    /// The grasp sequence, when the policy already planned it on the sim as it stands (to check the
    /// arm can make it); the attempt runs it instead of planning again.
    pub planned: Option<Task>,
}

impl Choice {
    /// The homework's picture of the choice: the 8 (rotated image | heat map) pairs for the affordance
    /// model, otherwise the observation with the grasp drawn on it.
    pub fn visualisation(&self, rgb: &RgbImage) -> RgbImage {
        match &self.explanation {
            Explanation::Heatmaps(maps) => maps.visualisation(),
            Explanation::Grasp | Explanation::Candidates { .. } => {
                action_visualisation(rgb, &self.grasp, None)
            }
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum PolicyError {
    #[error("the {policy} network failed: {source}")]
    Model {
        policy: String,
        source: candle_core::Error,
    },
}

/// Chooses one grasp per attempt.
pub trait Policy {
    /// The policy's name in reports (`oracle`, `random`, `affordance`, ...).
    fn name(&self) -> &str;

    /// A new bin with scene seed `seed` starts: policies with random streams reseed here, so a bin's
    /// result does not depend on which bins ran before it.
    fn begin_bin(&mut self, _seed: u64) {}

    /// The grasp to try, or `None` when the policy sees nothing it would pick.
    fn choose(&mut self, view: &PolicyView) -> Result<Option<Choice>, PolicyError>;
}
