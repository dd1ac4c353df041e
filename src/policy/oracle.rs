//! The oracle as a policy: ground-truth masks and depth, [`oracle_planner::next_pick`], and failures counted
//! per object from the bin's history, so the next attempt tries another candidate or another object.

use super::{Choice, Explanation, Policy, PolicyError, PolicyView};
use crate::geometry::grasp::ImageGrasp;
use crate::policy::oracle_planner;

/// The oracle. It keeps no state of its own: what failed comes from the history it is shown.
#[derive(Debug, Clone)]
pub struct OraclePolicy {
    /// When no candidate clears the gripper, try candidates that do not (a last resort in clutter,
    /// where the fingers may shove neighbours aside).
    without_clearance_last: bool,
    /// Round the grasp to whole pixels and keep it on the 8 rotation bins, as a person's labels are
    /// (the homework's labels.json).
    whole_pixels: bool,
}

impl Default for OraclePolicy {
    fn default() -> Self {
        Self::bin_picker()
    }
}

impl OraclePolicy {
    /// The oracle that empties bins: clear candidates first, then the others.
    pub fn bin_picker() -> Self {
        Self {
            without_clearance_last: true,
            whole_pixels: false,
        }
    }

    /// Only candidates that clear the gripper, at whole pixels (the homework labeling's oracle).
    pub fn clear_candidates_only() -> Self {
        Self {
            without_clearance_last: false,
            whole_pixels: true,
        }
    }

    /// Failures per mask id in `view`'s history: a grasp that lifted nothing (or the wrong thing), or
    /// a place whose object did not land in tote 2 (an object jammed between the open fingers).
    fn failures(view: &PolicyView) -> Vec<usize> {
        let mut failures = Vec::new();
        for r in view.history {
            let failed = !r.success || r.placed_in_tote_2 == Some(false);
            if let (true, Some(id)) = (failed, r.aimed_mask) {
                let id = id as usize;
                if failures.len() <= id {
                    failures.resize(id + 1, 0);
                }
                failures[id] += 1;
            }
        }
        failures
    }
}

impl Policy for OraclePolicy {
    fn name(&self) -> &str {
        "oracle"
    }

    fn choose(&mut self, view: &PolicyView) -> Result<Option<Choice>, PolicyError> {
        let failures = Self::failures(view);
        let (obs, camera) = (view.observation, view.camera);
        let gripper = &view.sim.workcell().gripper_geometry;
        let pick = match self.without_clearance_last {
            true => oracle_planner::next_pick(obs, camera, &failures, !self.whole_pixels, gripper),
            false => {
                let search = oracle_planner::Search {
                    check_clearance: true,
                    free_angle: !self.whole_pixels,
                    gripper: *gripper,
                };
                oracle_planner::next_pick_with(obs, camera, &failures, search)
            }
        };
        let Some(pick) = pick else {
            tracing::debug!(
                attempts = view.history.len(),
                "the oracle sees no object with a candidate left"
            );
            return Ok(None);
        };
        let candidate = pick.candidate();
        tracing::debug!(
            mask = pick.mask_id,
            taken = pick.taken,
            of = pick.candidates.len(),
            cost = candidate.cost,
            width_m = candidate.width_m,
            "oracle pick"
        );
        let grasp = match self.whole_pixels {
            true => ImageGrasp::new(
                candidate.grasp.x.round(),
                candidate.grasp.y.round(),
                candidate.grasp.angle_deg,
            ),
            false => candidate.grasp,
        };
        Ok(Some(Choice {
            grasp,
            score: None,
            target_mask: Some(pick.mask_id),
            skipped_picks: 0,
            cleared_depth: None,
            planned: None,
            explanation: Explanation::Candidates {
                taken: pick.taken,
                list: pick.candidates,
            },
        }))
    }
}
