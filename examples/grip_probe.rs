//! Grasps a lying chips can across its middle on seeded scenes, places it, and prints where each
//! finger sits in the grip and whether the can left the open jaw over tote 2 (a physics probe:
//! `cargo run --release --example grip_probe -- [OBJECT] [SEEDS]`).

use std::f64::consts::{FRAC_PI_2, PI};
use std::path::PathBuf;

use nalgebra::{Point3, Vector3};
use pickmap::geometry::grasp::WorldGrasp;
use pickmap::kinematics::ur5;
use pickmap::scene::{ObjectSet, Workcell};
use pickmap::sim::Sim;

fn main() -> anyhow::Result<()> {
    // RUST_LOG=pickmap=debug prints every phase of every grasp.
    tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::from_default_env())
        .init();
    let assets = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets");
    let set = ObjectSet::open(&assets.join("objects"))?;
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "YcbChipsCan".into());
    let seeds: u64 = args.next().map(|s| s.parse()).transpose()?.unwrap_or(20);
    let mut sim = Sim::new(Workcell::load(&assets)?, vec![set.load(&name)?])?;
    let (mut lifted, mut kept) = (0, 0);
    for seed in 0..seeds {
        sim.reset(seed, std::slice::from_ref(&name))?;
        let pose = sim.object_pose(&sim.objects()[0]);
        // Cylinder axis (URDF z); skip cans standing up.
        let axis = pose.rotation * Vector3::z();
        if axis.z.abs() > 0.5 {
            continue;
        }
        let radius_m = pose.translation.z - sim.object_min_z(&sim.objects()[0]);
        let top_z = pose.translation.z + radius_m;
        // Close across the axis (its heading turned by 90 degrees, folded into [-pi/2, pi/2)), at
        // the homework's grasp height.
        let yaw_rad = axis.y.atan2(axis.x).rem_euclid(PI) - FRAC_PI_2;
        let grasp = WorldGrasp {
            position_m: Point3::new(
                pose.translation.x,
                pose.translation.y,
                (top_z - 0.05).max(0.022),
            ),
            yaw_rad,
        };
        let outcome = sim.execute_grasp(&grasp);
        if let Err(reason) = outcome.result {
            println!("seed {seed}: grasp failed ({reason})");
            continue;
        }
        lifted += 1;
        let flange_from_world = ur5::world_from_flange(&sim.arm_joints()).inverse();
        let travel_m = sim
            .finger_poses()
            .map(|f| (flange_from_world * f).translation.x.abs());
        let place = sim.execute_place();
        if !place.in_tote_2 {
            kept += 1;
        }
        println!(
            "seed {seed}: finger travel in the grip left {:.4} m, right {:.4} m; in tote 2 after the place: {}",
            travel_m[0], travel_m[1], place.in_tote_2
        );
    }
    println!("{lifted} lifted, {kept} not released into tote 2");
    Ok(())
}
