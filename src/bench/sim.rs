//! `bench sim`: physics steps per second with a resting pile, and the wall time of a pick-and-place.

use std::path::Path;
use std::time::Instant;

use super::{BenchError, median};
use crate::evaluation::attempt::{AttemptSpec, run_attempt};
use crate::geometry::camera::Camera;
use crate::policy::OraclePolicy;
use crate::render::{RenderDevice, Renderer};
use crate::scene::ObjectSet;
use crate::sim::Sim;

/// What the reference PyBullet system needed for one pick-and-place (s).
pub const PYBULLET_PICK_AND_PLACE_S: f64 = 15.0;
/// Physics steps timed with the pile at rest.
pub const RESTING_STEPS: usize = 2400;

#[derive(Debug, Clone)]
pub struct SimTimings {
    pub objects: usize,
    pub spawn_s: f64,
    pub spawn_steps: u64,
    pub steps_per_s: f64,
    /// Wall time of each attempt that ended in tote 2 (grasp and place), and of every attempt (s).
    pub pick_and_place_s: Vec<f64>,
    pub attempt_s: Vec<f64>,
}

/// Drops every object of `set` with `seed`, times the resting pile, then lets the oracle empty the
/// bin for up to `attempts` attempts.
pub fn time_physics(
    device: RenderDevice,
    assets: &Path,
    set: &ObjectSet,
    attempts: usize,
    seed: u64,
    physics: crate::sim::PhysicsParams,
) -> Result<SimTimings, BenchError> {
    let names = set.names.clone();
    let mut sim = Sim::for_objects(assets, set, &names, physics)?;
    let start = Instant::now();
    sim.reset(seed, &names)?;
    let (spawn_s, spawn_steps) = (start.elapsed().as_secs_f64(), sim.steps());
    // Physics rate with the pile at rest and the arm holding still.
    let start = Instant::now();
    for _ in 0..RESTING_STEPS {
        sim.drive_arm(sim.arm_joints());
        sim.step();
    }
    let steps_per_s = RESTING_STEPS as f64 / start.elapsed().as_secs_f64();
    let camera = Camera::homework_top_down();
    let mut renderer = Renderer::new(device);
    let (mut attempt_s, mut pick_and_place_s, mut history) = (Vec::new(), Vec::new(), Vec::new());
    for index in 0..attempts {
        let start = Instant::now();
        let spec = AttemptSpec {
            index,
            target_object: None,
            scene_seed: seed,
            place: true,
            visualisation: None,
        };
        let policy = &mut OraclePolicy::bin_picker();
        let attempt = run_attempt(
            &mut sim,
            &mut renderer,
            &camera,
            policy,
            &history,
            &spec,
            &mut |_| {},
        )?;
        let Some(attempt) = attempt else { break };
        if attempt.record.placed_in_tote_2.is_some() {
            pick_and_place_s.push(start.elapsed().as_secs_f64());
        }
        attempt_s.push(start.elapsed().as_secs_f64());
        history.push(attempt.record);
    }
    Ok(SimTimings {
        objects: names.len(),
        spawn_s,
        spawn_steps,
        steps_per_s,
        pick_and_place_s,
        attempt_s,
    })
}

impl std::fmt::Display for SimTimings {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "spawn and settle of {} objects: {:.3} s wall, {} steps",
            self.objects, self.spawn_s, self.spawn_steps
        )?;
        writeln!(
            f,
            "physics with {} objects at rest: {:.0} steps/s ({:.1}x real time at 240 Hz)",
            self.objects,
            self.steps_per_s,
            self.steps_per_s / 240.0
        )?;
        write!(
            f,
            "full tote: median {:.3} s wall per successful pick-and-place (grasp + place, {} cycles), {:.3} s per attempt ({} attempts); the reference PyBullet system needed about {PYBULLET_PICK_AND_PLACE_S:.0} s",
            median(self.pick_and_place_s.clone()),
            self.pick_and_place_s.len(),
            median(self.attempt_s.clone()),
            self.attempt_s.len(),
        )
    }
}
