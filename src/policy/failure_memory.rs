//! A learned policy's memory of its failed grasps in a bin: a failed grasp stays suppressed while the
//! scene around it is unchanged, so an unchanged scene never gets the same failing grasp again
//! (without it the argmax of an unchanged scene repeats exactly).

use crate::evaluation::attempt::AttemptRecord;
use crate::geometry::grasp::ImageGrasp;
use crate::geometry::observation::Observation;

/// Half-size of the square of pixels compared around a failed grasp (px): at the homework camera a
/// pixel spans about 9 mm at the tote floor, so 6 px covers the open jaw (85 mm) either side.
pub const PATCH_RADIUS_PX: i64 = 6;
/// The scene around a failed grasp counts as unchanged while no pixel of its patch moved more than
/// this along the optical axis (m).
pub const UNCHANGED_DEPTH_M: f32 = 0.005;

/// A failed grasp and the depth around it when it was chosen.
#[derive(Debug, Clone)]
struct FailedGrasp {
    grasp: ImageGrasp,
    /// Depth of the patch's pixels (row-major; NaN outside the image).
    patch_depth_m: Vec<f32>,
}

/// The grasp chosen last, waiting for its outcome in the next attempt's history.
#[derive(Debug, Clone)]
struct Pending {
    /// Attempts in the history when it was chosen: its record is `history[attempt]`.
    attempt: usize,
    grasp: ImageGrasp,
    patch_depth_m: Vec<f32>,
}

#[derive(Debug, Clone, Default)]
pub struct FailureMemory {
    pending: Option<Pending>,
    failed: Vec<FailedGrasp>,
}

impl FailureMemory {
    /// Learns the outcome of the last choice from `history` (an empty history is a new bin: all is
    /// forgotten), and returns the failed grasps whose surroundings in `observation` are unchanged.
    pub fn suppressed(
        &mut self,
        history: &[AttemptRecord],
        observation: &Observation,
    ) -> Vec<ImageGrasp> {
        if history.is_empty() {
            self.failed.clear();
        }
        if let Some(p) = self.pending.take()
            && let Some(record) = history.get(p.attempt)
            && history.len() == p.attempt + 1
            && record.image_grasp == p.grasp
            && !record.success
        {
            self.failed.push(FailedGrasp {
                grasp: p.grasp,
                patch_depth_m: p.patch_depth_m,
            });
        }
        (self.failed.iter())
            .filter(|f| unchanged(&f.patch_depth_m, &patch(observation, &f.grasp)))
            .map(|f| f.grasp)
            .collect()
    }

    /// Remembers the grasp chosen on `observation` with `history` behind it.
    pub fn chose(
        &mut self,
        grasp: ImageGrasp,
        history: &[AttemptRecord],
        observation: &Observation,
    ) {
        self.pending = Some(Pending {
            attempt: history.len(),
            grasp,
            patch_depth_m: patch(observation, &grasp),
        });
    }
}

/// The depth of the square around the grasp's pixel.
fn patch(observation: &Observation, grasp: &ImageGrasp) -> Vec<f32> {
    let (cx, cy) = (grasp.x.round() as i64, grasp.y.round() as i64);
    let r = PATCH_RADIUS_PX;
    (cy - r..=cy + r)
        .flat_map(|y| (cx - r..=cx + r).map(move |x| (x, y)))
        .map(|(x, y)| observation.depth_at(x, y).unwrap_or(f32::NAN))
        .collect()
}

/// No pixel moved more than [`UNCHANGED_DEPTH_M`] (pixels outside the image on both sides agree).
fn unchanged(before: &[f32], now: &[f32]) -> bool {
    before.len() == now.len()
        && before
            .iter()
            .zip(now)
            .all(|(a, b)| (a.is_nan() && b.is_nan()) || (a - b).abs() <= UNCHANGED_DEPTH_M)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(depth_m: f32) -> Observation {
        let n = 32 * 32;
        Observation {
            width: 32,
            height: 32,
            rgb: vec![0; n * 3],
            depth_m: vec![depth_m; n],
            mask: vec![0; n],
        }
    }

    fn record(index: usize, grasp: ImageGrasp, success: bool) -> AttemptRecord {
        AttemptRecord {
            index,
            target_object: None,
            scene_seed: 0,
            image_grasp: grasp,
            world_grasp: None,
            affordance: None,
            success,
            aimed_at: None,
            aimed_mask: None,
            object: None,
            failure_reason: None,
            placed_in_tote_2: None,
            skipped_picks: 0,
            cleared_depth: None,
            visualisation: String::new(),
            timings: Default::default(),
        }
    }

    #[test]
    fn a_failed_grasp_stays_suppressed_until_its_surroundings_change() {
        let mut memory = FailureMemory::default();
        let scene = flat(0.6);
        let g = ImageGrasp::new(10.0, 12.0, 45.0);
        assert!(memory.suppressed(&[], &scene).is_empty());
        memory.chose(g, &[], &scene);
        let history = vec![record(0, g, false)];
        assert_eq!(memory.suppressed(&history, &scene), vec![g]);
        // Chosen again elsewhere, failed again: both are remembered.
        let h = ImageGrasp::new(25.0, 25.0, 0.0);
        memory.chose(h, &history, &scene);
        let history = vec![record(0, g, false), record(1, h, false)];
        assert_eq!(memory.suppressed(&history, &scene), vec![g, h]);
        // Something moved by 1 cm next to the first grasp (4 px away): only the second stays.
        let mut moved = scene.clone();
        moved.depth_m[12 * 32 + 14] = 0.59;
        assert_eq!(memory.suppressed(&history, &moved), vec![h]);
        // 4 mm is within the tolerance.
        moved.depth_m[12 * 32 + 14] = 0.596;
        assert_eq!(memory.suppressed(&history, &moved), vec![g, h]);
        // A new bin forgets.
        assert!(memory.suppressed(&[], &scene).is_empty());
    }

    #[test]
    fn successes_and_foreign_records_are_not_remembered() {
        let mut memory = FailureMemory::default();
        let scene = flat(0.6);
        let g = ImageGrasp::new(10.0, 12.0, 45.0);
        memory.chose(g, &[], &scene);
        assert!(memory.suppressed(&[record(0, g, true)], &scene).is_empty());
        // A record of another grasp (the choice was not run as chosen) teaches nothing.
        memory.chose(g, &[], &scene);
        let other = ImageGrasp::new(11.0, 12.0, 45.0);
        assert!(
            memory
                .suppressed(&[record(0, other, false)], &scene)
                .is_empty()
        );
    }
}
