//! The fixed workcell: ground, two totes, the UR5 on its mount and the gripper, loaded from `assets/`.

use std::path::Path;

use nalgebra::{Isometry3, Point3};

use super::description::Model;
use super::error::SceneResult;
use super::gripper_geometry::{GripperGeometry, LEFT_FINGER_JOINT};
use super::snapshot::{BACKGROUND_MASK_ID, SceneSnapshot};
use super::urdf::load_urdf;
use crate::kinematics::ur5;
use crate::scene::chain::{JointPositions, link_poses};

/// Centre of tote 1's footprint on the ground (m); the camera looks into it.
pub const TOTE_1_CENTRE_M: [f64; 3] = [0.5, 0.0, 0.0];
/// Centre of tote 2's footprint (m); objects are placed there.
pub const TOTE_2_CENTRE_M: [f64; 3] = [-0.5, 0.0, 0.0];
/// Height of the tote floor's top surface (m).
pub const TOTE_FLOOR_TOP_M: f64 = 0.012;
/// Outer size of a tote (m).
pub const TOTE_OUTER_SIZE_M: [f64; 3] = [0.665, 0.88, 0.20];
/// Wall thickness of a tote (m).
pub const TOTE_WALL_M: f64 = 0.015;
/// Object spawn region in tote 1 (homework): x, y ranges (m).
pub const SPAWN_X_M: [f64; 2] = [0.38, 0.62];
pub const SPAWN_Y_M: [f64; 2] = [-0.22, 0.22];

/// Which tote a point lies over.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tote {
    One,
    Two,
}

impl Tote {
    pub fn centre(self) -> Point3<f64> {
        let c = match self {
            Tote::One => TOTE_1_CENTRE_M,
            Tote::Two => TOTE_2_CENTRE_M,
        };
        Point3::new(c[0], c[1], c[2])
    }

    /// Whether `p` lies over the tote's inner footprint, at any height.
    pub fn is_over(self, p: &Point3<f64>) -> bool {
        self.is_over_inset(p, 0.0)
    }

    /// Whether `p` lies over the tote's inner footprint shrunk by `inset_m` on every side.
    pub fn is_over_inset(self, p: &Point3<f64>, inset_m: f64) -> bool {
        let c = self.centre();
        (p.x - c.x).abs() <= TOTE_OUTER_SIZE_M[0] / 2.0 - TOTE_WALL_M - inset_m
            && (p.y - c.y).abs() <= TOTE_OUTER_SIZE_M[1] / 2.0 - TOTE_WALL_M - inset_m
    }

    /// Whether `p` lies inside the tote's inner volume (between the walls, above the floor, below the rim).
    pub fn contains(self, p: &Point3<f64>) -> bool {
        self.is_over(p) && p.z >= TOTE_FLOOR_TOP_M - 0.005 && p.z <= TOTE_OUTER_SIZE_M[2] + 0.05
    }
}

/// The static models of the scene and where they stand.
#[derive(Debug, Clone)]
pub struct Workcell {
    pub ground: Model,
    pub tote: Model,
    pub robot: Model,
    pub gripper: Model,
    /// The gripper's dimensions, read from `gripper` when loaded.
    pub gripper_geometry: GripperGeometry,
}

impl Workcell {
    pub fn load(assets: &Path) -> SceneResult<Self> {
        let gripper_path = assets.join("gripper/gripper.urdf");
        let gripper = load_urdf(&gripper_path)?;
        let gripper_geometry = GripperGeometry::from_model(&gripper, gripper_path)?;
        Ok(Self {
            ground: load_urdf(&assets.join("ground/ground.urdf"))?,
            tote: load_urdf(&assets.join("tote/tote.urdf"))?,
            robot: load_urdf(&assets.join("robot/ur5.urdf"))?,
            gripper,
            gripper_geometry,
        })
    }

    /// Ground and both totes (what the camera sees besides objects).
    pub fn environment_snapshot(&self) -> SceneSnapshot {
        let mut s = SceneSnapshot::default();
        let none = JointPositions::new();
        s.add_model(
            &self.ground,
            &link_poses(&self.ground, &Isometry3::identity(), &none),
            BACKGROUND_MASK_ID,
        );
        for tote in [Tote::One, Tote::Two] {
            let pose = Isometry3::translation(tote.centre().x, tote.centre().y, tote.centre().z);
            s.add_model(
                &self.tote,
                &link_poses(&self.tote, &pose, &none),
                BACKGROUND_MASK_ID,
            );
        }
        s
    }

    /// How far each finger travels from closed to fully open (m): the upper limit of the gripper
    /// URDF's finger joint.
    pub fn open_finger_m(&self) -> f64 {
        self.gripper_geometry.finger_travel_m
    }

    /// The robot at `joints_rad` with the gripper on its flange, each finger open by `finger_m`.
    pub fn robot_snapshot(&self, joints_rad: &[f64; 6], finger_m: f64) -> SceneSnapshot {
        let mut s = SceneSnapshot::default();
        let robot_poses = link_poses(
            &self.robot,
            &Isometry3::identity(),
            &arm_positions(joints_rad),
        );
        s.add_model(&self.robot, &robot_poses, BACKGROUND_MASK_ID);
        let flange = self
            .robot
            .link_index(ur5::FLANGE_LINK)
            .map(|i| robot_poses[i])
            .unwrap_or_else(Isometry3::identity);
        let mut fingers = JointPositions::new();
        fingers.insert(LEFT_FINGER_JOINT.into(), finger_m);
        s.add_model(
            &self.gripper,
            &link_poses(&self.gripper, &flange, &fingers),
            BACKGROUND_MASK_ID,
        );
        s
    }
}

/// The six UR5 joint values keyed by their URDF names.
pub fn arm_positions(joints_rad: &[f64; 6]) -> JointPositions {
    ur5::JOINT_NAMES
        .iter()
        .zip(joints_rad)
        .map(|(n, q)| (n.to_string(), *q))
        .collect()
}
