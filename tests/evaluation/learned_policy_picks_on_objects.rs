//! The shipped `affordance_improved` only picks where the depth image shows an object in tote 1:
//! on a bin where its heat maps rate the pile left below the bare floor, every attempt is still
//! aimed at an object (read from the camera's segmentation mask, which the policy never sees).

use crate::common;

use pickmap::evaluation::attempt::{Attempt, AttemptError, BinObserver, BinSpec, run_bin};
use pickmap::geometry::camera::Camera;
use pickmap::policy::PolicySpec;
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
    let set = common::sim::object_set();
    let names = set.names.clone();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let mut sim = common::sim::sim_with(&refs);
    let mut renderer = common::renderer();
    let spec = PolicySpec::parse("affordance_improved", std::path::Path::new("data")).unwrap();
    let mut policy = spec.build(0, 0).unwrap();
    // Without the rule, 6 of this bin's 25 attempts go to the bare floor and the image's corners
    // while objects are left (the two cans among them stay to the end).
    let bin = BinSpec {
        seed: 50_000_001,
        objects: &names,
        attempts: 25,
        visualisation_dir: None,
    };
    let mut aims = Aims::default();
    run_bin(
        &mut sim,
        &mut renderer,
        &Camera::homework_top_down(),
        policy.as_mut(),
        &bin,
        &mut aims,
    )
    .unwrap();
    let at_nothing: Vec<_> = (aims.0.iter().enumerate())
        .filter(|(_, (object, _))| object.is_none())
        .map(|(i, (_, pixel))| (i, *pixel))
        .collect();
    assert_eq!(aims.0.len(), 25, "the bin ended early");
    assert!(
        at_nothing.is_empty(),
        "attempts aimed at no object: {at_nothing:?}"
    );
}
