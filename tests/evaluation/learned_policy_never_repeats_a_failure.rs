//! The shipped `affordance_improved`, with its bin-picking rules (failure memory, discount, surface
//! centring, clearance check), never tries a grasp that failed again while the scene around it is
//! unchanged: over a whole cluttered bin with many failures, a repeated pixel and rotation after a
//! failure always comes with a moved patch of depth around it.

use crate::common;

use pickmap::evaluation::attempt::{Attempt, AttemptError, BinObserver};
use pickmap::geometry::grasp::ImageGrasp;
use pickmap::geometry::observation::Observation;
use pickmap::policy::{PATCH_RADIUS_PX, UNCHANGED_DEPTH_M};
use pickmap::sim::Sim;

/// Keeps every attempt's grasp, outcome and the depth it was chosen on.
#[derive(Default)]
struct Keep(Vec<(ImageGrasp, bool, Observation)>);

impl BinObserver<AttemptError> for Keep {
    fn attempt(&mut self, a: &Attempt, _sim: &Sim) -> Result<(), AttemptError> {
        self.0.push((
            a.record.image_grasp,
            a.record.success,
            a.observation.clone(),
        ));
        Ok(())
    }
}

/// Whether some pixel of the patch around `g` moved more than the memory's threshold.
fn patch_moved(before: &Observation, after: &Observation, g: &ImageGrasp) -> bool {
    let (x0, y0) = (g.x.round() as i64, g.y.round() as i64);
    let r = PATCH_RADIUS_PX;
    (y0 - r..=y0 + r).any(|y| {
        (x0 - r..=x0 + r).any(|x| match (before.depth_at(x, y), after.depth_at(x, y)) {
            (Ok(a), Ok(b)) => (a - b).abs() > UNCHANGED_DEPTH_M,
            _ => false,
        })
    })
}

#[test]
fn no_failed_grasp_is_tried_again_on_an_unchanged_scene() {
    let mut keep = Keep::default();
    common::sim::run_shipped_learned_bin(40_000_002, &mut keep);
    let attempts = keep.0;
    let failures = attempts.iter().filter(|a| !a.1).count();
    assert!(
        failures >= 5,
        "the bin should test the rule: {failures} failures"
    );
    for (i, (failed, success, before)) in attempts.iter().enumerate() {
        if *success {
            continue;
        }
        for (later, _, after) in &attempts[i + 1..] {
            let same = (later.x - failed.x).hypot(later.y - failed.y) <= 0.5
                && later.nearest_bin() == failed.nearest_bin();
            assert!(
                !same || patch_moved(before, after, failed),
                "attempt {i}'s failed grasp {failed:?} tried again on an unchanged scene"
            );
        }
    }
}
