//! A soak: 1000 seeded random image grasps across 40 cluttered bins, through the one attempt
//! function every tool uses. After every physics step no pose is NaN, no object has passed through
//! the floor (its centre below the ground) and none is beyond the workcell; after every attempt
//! tote 1 + tote 2 + lost equals what was spawned. It prints how deep any object was pressed into
//! the floor (rapier's contacts are soft: a light object wedged by a pad sinks centimetres in).

use crate::common;

use pickmap::evaluation::attempt::{BinObserver, BinSpec, NoObserver, run_bin};
use pickmap::geometry::camera::Camera;
use pickmap::policy::RandomPolicy;
use pickmap::sim::Sim;

/// Far enough that nothing the arm throws stays inside, near enough to catch a body flying off (m).
const WORKCELL_HALF_M: f64 = 3.0;

struct Sanity {
    spawned: usize,
    steps: u64,
    attempts: usize,
    problem: Option<String>,
    /// The lowest any object's lowest point went (m; the ground is at 0, under the tote floor).
    lowest_m: f64,
}

impl Sanity {
    fn check(&mut self, sim: &Sim, when: &str) {
        if self.problem.is_some() {
            return;
        }
        if sim.has_nan() {
            self.problem = Some(format!("{when}: a pose or velocity is NaN"));
            return;
        }
        for o in sim.objects() {
            let p = sim.object_position(o);
            let low = sim.object_min_z(o);
            self.lowest_m = self.lowest_m.min(low);
            if !(p.x.abs() < WORKCELL_HALF_M
                && p.y.abs() < WORKCELL_HALF_M
                && p.z < WORKCELL_HALF_M)
                || p.z < 0.0
            {
                let flange = pickmap::kinematics::ur5::world_from_flange(&sim.arm_joints());
                self.problem = Some(format!(
                    "{when}: {} at {:?}, lowest point {low:.3} m (flange at {:?}, opening {:.3} m)\n{}{}",
                    o.name,
                    p.coords.as_slice(),
                    flange.translation.vector.as_slice(),
                    sim.gripper_opening_m(),
                    sim.finger_contact_report(),
                    sim.arm_contact_report(),
                ));
                return;
            }
        }
    }
}

impl BinObserver<pickmap::evaluation::attempt::AttemptError> for Sanity {
    fn attempt(
        &mut self,
        attempt: &pickmap::evaluation::attempt::Attempt,
        sim: &Sim,
    ) -> Result<(), pickmap::evaluation::attempt::AttemptError> {
        self.attempts += 1;
        let c = sim.counts();
        let total = c.in_tote_1 + c.in_tote_2 + c.elsewhere;
        if total != self.spawned && self.problem.is_none() {
            self.problem = Some(format!(
                "attempt {}: {total} objects counted, {} spawned",
                attempt.record.index, self.spawned
            ));
        }
        self.check(sim, &format!("after attempt {}", attempt.record.index));
        Ok(())
    }

    fn step(&mut self, sim: &Sim) {
        self.steps += 1;
        self.check(sim, &format!("physics step {}", self.steps));
    }
}

#[test]
fn a_thousand_random_grasps_keep_every_object_in_the_world() {
    let set = common::sim::object_set();
    let all: Vec<&str> = set.names.iter().map(String::as_str).collect();
    let mut sim = common::sim::sim_with(&all);
    let mut renderer = common::renderer();
    let camera = Camera::homework_top_down();
    let mut policy = RandomPolicy::new(7);
    let mut sanity = Sanity {
        spawned: set.names.len(),
        steps: 0,
        attempts: 0,
        problem: None,
        lowest_m: f64::INFINITY,
    };
    let _ = NoObserver;
    for bin in 0..40u64 {
        let spec = BinSpec {
            seed: 70_000_000 + bin,
            objects: &set.names,
            attempts: 25,
            visualisation_dir: None,
        };
        // Every attempt is spent: a random policy never empties a bin of 15.
        run_bin(
            &mut sim,
            &mut renderer,
            &camera,
            &mut policy,
            &spec,
            &mut sanity,
        )
        .unwrap();
        if let Some(problem) = &sanity.problem {
            panic!("bin seed {}: {problem}", spec.seed);
        }
    }
    assert!(
        sanity.attempts >= 990,
        "only {} attempts ran",
        sanity.attempts
    );
    println!(
        "{} attempts, {} physics steps, lowest point of any object {:.4} m",
        sanity.attempts, sanity.steps, sanity.lowest_m
    );
}
