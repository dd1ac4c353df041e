//! Simulator helpers for the tests.
#![allow(dead_code)]

use pickmap::geometry::camera::Camera;
use pickmap::geometry::grasp::WorldGrasp;
use pickmap::geometry::observation::Observation;
use pickmap::render::Renderer;
use pickmap::scene::{ObjectSet, Workcell};
use pickmap::sim::Sim;

pub fn object_set() -> ObjectSet {
    ObjectSet::open(&super::assets().join("objects")).unwrap()
}

/// A simulator that can spawn `names`.
pub fn sim_with(names: &[&str]) -> Sim {
    let set = object_set();
    let models = names.iter().map(|n| set.load(n).unwrap()).collect();
    Sim::new(Workcell::load(&super::assets()).unwrap(), models).unwrap()
}

pub fn names(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

/// The oracle's best grasp on object `mask_id` as a world grasp, with the observation it came from.
pub fn oracle_world_grasp(
    sim: &Sim,
    renderer: &mut Renderer,
    mask_id: u32,
) -> Option<(WorldGrasp, Observation)> {
    let camera = Camera::homework_top_down();
    let obs = renderer.observe(&sim.snapshot(false), &camera).unwrap();
    let c = pickmap::policy::oracle_planner::candidates(
        &obs,
        &camera,
        mask_id,
        &sim.workcell().gripper_geometry,
    )
    .first()
    .copied()?;
    Some((obs.world_grasp(&camera, &c.grasp).unwrap(), obs))
}

/// Runs the shipped `affordance_improved`, with its bin-picking rules, on a whole cluttered bin of
/// all 15 shipped objects (25 attempts) from `seed`, reporting every attempt to `observer`.
pub fn run_shipped_learned_bin(
    seed: u64,
    observer: &mut impl pickmap::evaluation::attempt::BinObserver<
        pickmap::evaluation::attempt::AttemptError,
    >,
) {
    use pickmap::evaluation::attempt::{BinSpec, run_bin};
    let set = object_set();
    let names = set.names.clone();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let mut sim = sim_with(&refs);
    let mut renderer = super::renderer();
    let spec =
        pickmap::policy::PolicySpec::parse("affordance_improved", std::path::Path::new("data"))
            .unwrap();
    let mut policy = spec.build(0, 0).unwrap();
    let bin = BinSpec {
        seed,
        objects: &names,
        attempts: 25,
        visualisation_dir: None,
    };
    run_bin(
        &mut sim,
        &mut renderer,
        &Camera::homework_top_down(),
        policy.as_mut(),
        &bin,
        observer,
    )
    .unwrap();
}
