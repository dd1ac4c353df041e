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

/// Frames of the DH chain in the base frame: `frames[i]` is frame i (frame 0 = base, frame 6 = flange).
pub fn dh_frames(q: &[f64; 6]) -> [Isometry3<f64>; 7] {
    let mut frames = [Isometry3::identity(); 7];
    for i in 0..6 {
        frames[i + 1] = frames[i] * dh_step(q[i], DH_D_M[i], DH_A_M[i], DH_ALPHA_RAD[i]);
    }
    frames
}

/// Geometric Jacobian (rows: linear velocity, angular velocity) of the flange in the base frame.
pub fn jacobian(q: &[f64; 6]) -> nalgebra::Matrix6<f64> {
    let frames = dh_frames(q);
    let p_end = frames[6].translation.vector;
    let mut j = nalgebra::Matrix6::zeros();
    for (i, frame) in frames.iter().take(6).enumerate() {
        let z = frame.rotation * Vector3::z();
        let p = frame.translation.vector;
        let linear = z.cross(&(p_end - p));
        j.fixed_view_mut::<3, 1>(0, i).copy_from(&linear);
        j.fixed_view_mut::<3, 1>(3, i).copy_from(&z);
    }
    j
}

/// Inverse kinematics could not reach the pose.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "UR5 cannot reach flange pose at ({x:.4}, {y:.4}, {z:.4}) m in the base frame: \
     best residual {position_error_m:.2e} m, {orientation_error_rad:.2e} rad after {iterations} iterations"
)]
pub struct Unreachable {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub position_error_m: f64,
    pub orientation_error_rad: f64,
    pub iterations: usize,
}

/// Position tolerance of [`inverse_kinematics`] (m).
pub const IK_POSITION_TOLERANCE_M: f64 = 1e-6;
/// Orientation tolerance of [`inverse_kinematics`] (rad).
pub const IK_ORIENTATION_TOLERANCE_RAD: f64 = 1e-6;

/// Joints that put the flange at `base_from_flange`, found by damped least squares from `seed`
/// (the current joints), so the solution is the one nearest the seed along a continuous path.
pub fn inverse_kinematics(
    base_from_flange_target: &Isometry3<f64>,
    seed: &[f64; 6],
) -> Result<[f64; 6], Unreachable> {
    const MAX_ITERATIONS: usize = 300;
    const DAMPING: f64 = 0.02;
    const MAX_STEP_RAD: f64 = 0.3;
    let mut q = *seed;
    let target_p = base_from_flange_target.translation.vector;
    let mut best = (f64::INFINITY, f64::INFINITY);
    for _ in 0..MAX_ITERATIONS {
        let current = base_from_flange(&q);
        let dp = target_p - current.translation.vector;
        let dr = (base_from_flange_target.rotation * current.rotation.inverse()).scaled_axis();
        best = (dp.norm(), dr.norm());
        if best.0 < IK_POSITION_TOLERANCE_M && best.1 < IK_ORIENTATION_TOLERANCE_RAD {
            return Ok(q);
        }
        let error = nalgebra::Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z);
        let j = jacobian(&q);
        let jjt = j * j.transpose() + nalgebra::Matrix6::identity() * DAMPING * DAMPING;
        let Some(solved) = jjt.lu().solve(&error) else {
            break;
        };
        let mut dq = j.transpose() * solved;
        let largest = dq.amax();
        if largest > MAX_STEP_RAD {
            dq *= MAX_STEP_RAD / largest;
        }
        for (qi, dqi) in q.iter_mut().zip(dq.iter()) {
            *qi += dqi;
        }
    }
    Err(Unreachable {
        x: target_p.x,
        y: target_p.y,
        z: target_p.z,
        position_error_m: best.0,
        orientation_error_rad: best.1,
        iterations: MAX_ITERATIONS,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobian_matches_finite_differences() {
        let q = [-3.0, -1.4, 1.6, -1.7, -1.5, 0.3];
        let j = jacobian(&q);
        let h = 1e-7;
        for i in 0..6 {
            let mut qp = q;
            qp[i] += h;
            let dp = (base_from_flange(&qp).translation.vector
                - base_from_flange(&q).translation.vector)
                / h;
            for r in 0..3 {
                assert!(
                    (j[(r, i)] - dp[r]).abs() < 1e-5,
                    "joint {i} row {r}: {} vs {}",
                    j[(r, i)],
                    dp[r]
                );
            }
        }
    }

    #[test]
    fn ik_reaches_top_down_poses_over_tote_one_and_fails_far_away() {
        let home_flange = base_from_flange(&HOME_JOINTS_RAD);
        for (dx, dy, dz, yaw) in [
            (0.0, 0.0, -0.3, 0.0),
            (0.1, -0.2, -0.55, 1.0),
            (-0.15, 0.25, -0.6, -1.4),
            (0.12, 0.1, -0.45, 2.5),
        ] {
            let target = Isometry3::from_parts(
                Translation3::from(home_flange.translation.vector + Vector3::new(dx, dy, dz)),
                home_flange.rotation * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
            );
            let q = inverse_kinematics(&target, &HOME_JOINTS_RAD).unwrap();
            let reached = base_from_flange(&q);
            assert!((reached.translation.vector - target.translation.vector).norm() < 1e-5);
            assert!(reached.rotation.angle_to(&target.rotation) < 1e-5);
        }
        let far = Isometry3::translation(2.0, 0.0, 0.0) * home_flange.rotation;
        let err = inverse_kinematics(&far, &HOME_JOINTS_RAD).unwrap_err();
        assert!(err.position_error_m > 0.5, "{err}");
        assert!(err.to_string().contains("cannot reach"));
    }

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
