//! A trained network as a policy, with the rules a bin picker needs on top of the argmax: failure
//! suppression over the last attempts, and passing over picks the arm cannot make.

use std::path::{Path, PathBuf};

use super::{Choice, Explanation, Policy, PolicyError, PolicyView};
use crate::model::Net;
use crate::model::predict::{predict_action, predict_affordance};
use crate::sim::task::Task;

/// At most this many unreachable picks are passed over in one attempt (then the last one is tried).
pub const MAX_SKIPPED_PICKS: usize = 16;

/// A network of either kind.
pub struct LearnedPolicy {
    net: Net,
    name: String,
    /// Failure suppression: the last K attempts of the bin are suppressed in the affordance maps.
    n_past_actions: usize,
    checkpoint: Option<PathBuf>,
}

impl LearnedPolicy {
    /// `name` is what reports call it (e.g. `affordance_improved`); `checkpoint` where `net` came from.
    pub fn new(
        net: Net,
        name: impl Into<String>,
        n_past_actions: usize,
        checkpoint: Option<PathBuf>,
    ) -> Self {
        Self {
            net,
            name: name.into(),
            n_past_actions,
            checkpoint,
        }
    }

    /// Where the network's weights came from, if from a file.
    pub fn checkpoint(&self) -> Option<&Path> {
        self.checkpoint.as_deref()
    }
}

impl Policy for LearnedPolicy {
    fn name(&self) -> &str {
        &self.name
    }

    fn choose(&mut self, view: &PolicyView) -> Result<Option<Choice>, PolicyError> {
        let rgb = view.observation.rgb_image();
        let failed = |source| PolicyError::Model {
            policy: self.name.clone(),
            source,
        };
        let choice = match &self.net {
            Net::Affordance(model) => {
                let past = view.recent_grasps(self.n_past_actions);
                let mut maps = predict_affordance(model, &rgb, &past).map_err(failed)?;
                // Like any bin picker, pass over picks the arm cannot reach (or whose pixel has no
                // depth), taking the next best: otherwise a static scene repeats the same dead pick.
                let mut planned = None;
                let rejected = maps.pick_executable(&past, MAX_SKIPPED_PICKS, |g| {
                    let task = (view.observation.world_grasp(view.camera, g).ok())
                        .and_then(|w| Task::grasp(view.sim, &w).ok());
                    let executable = task.is_some();
                    planned = task;
                    executable
                });
                if !rejected.is_empty() {
                    tracing::debug!(?rejected, "passed over picks the arm cannot make");
                }
                Choice {
                    grasp: maps.grasp,
                    score: Some(maps.affordance),
                    target_mask: None,
                    skipped_picks: rejected.len(),
                    explanation: Explanation::Heatmaps(Box::new(maps)),
                    planned,
                }
            }
            Net::ActionRegression(model) => Choice {
                grasp: predict_action(model, &rgb).map_err(failed)?,
                score: None,
                target_mask: None,
                skipped_picks: 0,
                explanation: Explanation::Grasp,
                planned: None,
            },
        };
        Ok(Some(choice))
    }
}
