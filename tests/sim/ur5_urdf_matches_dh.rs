//! Forward kinematics through the UR5 URDF's joint chain equals the DH model at seeded random joints.

use crate::common;

use nalgebra::{Isometry3, Vector3};
use pickmap::kinematics::ur5;
use pickmap::scene::chain::link_poses;
use pickmap::scene::workcell::{Tote, arm_positions};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[test]
fn urdf_chain_equals_dh_at_twenty_random_joint_vectors() {
    let robot = common::workcell().robot;
    let flange = robot.link_index(ur5::FLANGE_LINK).expect("flange link");
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    for _ in 0..20 {
        let q: [f64; 6] =
            std::array::from_fn(|_| rng.random_range(-std::f64::consts::PI..std::f64::consts::PI));
        let from_urdf = link_poses(&robot, &Isometry3::identity(), &arm_positions(&q))[flange];
        let from_dh = ur5::world_from_flange(&q);
        let dp = (from_urdf.translation.vector - from_dh.translation.vector).norm();
        let dr = from_urdf.rotation.angle_to(&from_dh.rotation);
        assert!(dp < 1e-5, "q = {q:?}: position differs by {dp} m");
        assert!(dr < 1e-5, "q = {q:?}: orientation differs by {dr} rad");
    }
}

#[test]
fn home_puts_the_flange_above_tote_one_and_place_above_tote_two() {
    let robot = common::workcell().robot;
    let flange = robot.link_index(ur5::FLANGE_LINK).unwrap();
    let at = |q: &[f64; 6]| link_poses(&robot, &Isometry3::identity(), &arm_positions(q))[flange];
    let home = at(&ur5::HOME_JOINTS_RAD);
    let p = home.translation.vector;
    let over_tote = |tote: Tote, p: &Vector3<f64>| {
        let c = tote.centre();
        (p.x - c.x).abs() < 0.3 && (p.y - c.y).abs() < 0.4 && p.z > 0.5
    };
    assert!(over_tote(Tote::One, &p), "home flange at {p}");
    assert!(
        (home.rotation * Vector3::z() - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-9,
        "tool points down"
    );
    let place = at(&ur5::PLACE_JOINTS_RAD).translation.vector;
    assert!(over_tote(Tote::Two, &place), "place flange at {place}");
    // The robot base stands on its mount.
    let base = link_poses(&robot, &Isometry3::identity(), &arm_positions(&[0.0; 6]))
        [robot.link_index("base_link").unwrap()];
    assert!((base.translation.vector - Vector3::new(0.0, 0.0, 0.4)).norm() < 1e-12);
}
