//! The UR5's standard DH model and the homework's joint configurations.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// DH `d` (m), joints 1..6.
pub const DH_D_M: [f64; 6] = [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823];
/// DH `a` (m).
pub const DH_A_M: [f64; 6] = [0.0, -0.425, -0.39225, 0.0, 0.0, 0.0];
/// DH `alpha` (rad).
pub const DH_ALPHA_RAD: [f64; 6] = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
/// The robot base sits on a mount at this world position (m), unrotated.
pub const BASE_POSITION_M: [f64; 3] = [0.0, 0.0, 0.4];
/// Joints that put the gripper above tote 1.
pub const HOME_JOINTS_RAD: [f64; 6] = [-PI, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, 0.0];
/// Joints that put the gripper above tote 2.
pub const PLACE_JOINTS_RAD: [f64; 6] = [0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, 0.0];
/// Names of the six arm joints in the URDF, base to wrist.
pub const JOINT_NAMES: [&str; 6] = [
    "shoulder_pan_joint",
    "shoulder_lift_joint",
    "elbow_joint",
    "wrist_1_joint",
    "wrist_2_joint",
    "wrist_3_joint",
];
/// Name of the flange link in the URDF (the tool mounting face).
pub const FLANGE_LINK: &str = "flange";

/// One standard DH step: `Rz(theta) Tz(d) Tx(a) Rx(alpha)`.
pub fn dh_step(theta: f64, d: f64, a: f64, alpha: f64) -> Isometry3<f64> {
    let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta);
    let rx = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), alpha);
    Isometry3::from_parts(Translation3::identity(), rz)
        * Isometry3::from_parts(Translation3::new(a, 0.0, d), rx)
}

/// Pose of the flange in the robot base frame.
pub fn base_from_flange(q: &[f64; 6]) -> Isometry3<f64> {
    (0..6).fold(Isometry3::identity(), |t, i| {
        t * dh_step(q[i], DH_D_M[i], DH_A_M[i], DH_ALPHA_RAD[i])
    })
}

/// Pose of the robot base in the world.
pub fn world_from_base() -> Isometry3<f64> {
    Isometry3::translation(BASE_POSITION_M[0], BASE_POSITION_M[1], BASE_POSITION_M[2])
}

/// Pose of the flange in the world.
pub fn world_from_flange(q: &[f64; 6]) -> Isometry3<f64> {
    world_from_base() * base_from_flange(q)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_pose_matches_hand_calculation() {
        // All joints 0: the arm stretches along base -x by a2 + a3, and the wrist offsets add up in -y / +z.
        let t = base_from_flange(&[0.0; 6]).translation.vector;
        let expected = Vector3::new(-0.425 - 0.39225, -(0.10915 + 0.0823), 0.089159 - 0.09465);
        assert!((t - expected).norm() < 1e-12, "{t} vs {expected}");
    }

    #[test]
    fn home_points_the_tool_down_above_tote_one() {
        let flange = world_from_flange(&HOME_JOINTS_RAD);
        let p = flange.translation.vector;
        assert!(
            p.x > 0.4 && p.x < 0.6 && p.y.abs() < 0.2 && p.z > 0.7,
            "{p}"
        );
        let tool_axis = flange.rotation * Vector3::z();
        assert!(
            (tool_axis - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-12,
            "{tool_axis}"
        );
        let place = world_from_flange(&PLACE_JOINTS_RAD).translation.vector;
        assert!(place.x < -0.4 && place.x > -0.6, "{place}");
    }
}
