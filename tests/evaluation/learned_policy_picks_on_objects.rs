//! The shipped `affordance_improved` only picks where the depth image shows an object in tote 1:
//! on a bin where its heat maps rate the pile left below the bare floor, every attempt is still
//! aimed at an object (read from the camera's segmentation mask, which the policy never sees).

use crate::common;

use pickmap::evaluation::attempt::{Attempt, AttemptError, BinObserver};
use pickmap::sim::Sim;

/// Keeps what every attempt was aimed at, and where.
#[derive(Default)]
struct Aims(Vec<(Option<String>, (f64, f64))>);

impl BinObserver<AttemptError> for Aims {
    fn attempt(&mut self, a: &Attempt, _sim: &Sim) -> Result<(), AttemptError> {
        let g = a.record.image_grasp;
        self.0.push((a.record.aimed_at.clone(), (g.x, g.y)));
        Ok(())
    }
}

#[test]
fn every_pick_is_aimed_at_an_object() {
    // Without the rule, 6 of this bin's 25 attempts go to the bare floor and the image's corners
    // while objects are left (the two cans among them stay to the end). With the CPU rasteriser's
    // images the bin can end with only those two cans left, every pick on them tried and the next
    // best picks all off them: then one last attempt may go to the floor, no more.
    let mut aims = Aims::default();
    common::sim::run_shipped_learned_bin(50_000_001, &mut aims);
    let at_nothing: Vec<_> = (aims.0.iter().enumerate())
        .filter(|(_, (object, _))| object.is_none())
        .map(|(i, (_, pixel))| (i, *pixel))
        .collect();
    assert_eq!(aims.0.len(), 25, "the bin ended early");
    assert!(
        at_nothing.len() <= 1 && at_nothing.iter().all(|&(i, _)| i == 24),
        "attempts aimed at no object: {at_nothing:?}"
    );
}
