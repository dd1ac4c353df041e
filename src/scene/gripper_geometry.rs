//! The parallel-jaw gripper's dimensions as the planners need them, read from the loaded gripper
//! URDF (finger travel, pads, the palm's lowest part) instead of copied numbers.

use std::path::PathBuf;

use nalgebra::{Isometry3, Vector3};

use super::SceneError;
use super::description::{Collision, Model};
use super::workcell::TOTE_FLOOR_TOP_M;

/// Names the gripper URDF must use.
pub const LEFT_FINGER_JOINT: &str = "left_finger_joint";
pub const RIGHT_FINGER_JOINT: &str = "right_finger_joint";
pub const TOOL_TIP_LINK: &str = "tool_tip";

/// The pads stay this far above the tote floor at the lowest tool tip (m).
const FLOOR_CLEARANCE_M: f64 = 0.003;

/// Gripper dimensions in the flange frame (z: the approach direction, x: the closing axis).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GripperGeometry {
    /// Each finger's travel from closed to fully open (m): the finger joint's upper limit. The
    /// finger frame sits on its pad's inner face, so the open pads are this far from the centre.
    pub finger_travel_m: f64,
    /// How far the open finger's outer face lies from the centre along the closing axis (m).
    pub finger_outer_m: f64,
    /// Width of the pad across the closing axis (m).
    pub pad_width_m: f64,
    /// Half the pad's height (m): the tool tip is the pad centre.
    pub pad_half_height_m: f64,
    /// Flange to tool tip along the approach axis (m).
    pub tool_tip_m: f64,
    /// How far the palm's lowest part (the finger rail) sits above the tool tip (m).
    pub palm_above_tip_m: f64,
    /// Footprint of the palm's lowest part: along the closing axis and across it (m).
    pub palm_bottom_length_m: f64,
    pub palm_bottom_width_m: f64,
}

impl GripperGeometry {
    /// Reads the dimensions from `model` (loaded from `path`, named in errors). The pad is the
    /// finger's collision shape nearest the closing centre; the palm's lowest part is the palm
    /// collision shape reaching furthest along the approach axis.
    pub fn from_model(model: &Model, path: PathBuf) -> Result<Self, SceneError> {
        let malformed = |message: String| SceneError::MalformedUrdf {
            path: path.clone(),
            message,
        };
        let joint = (model.joint_index(LEFT_FINGER_JOINT))
            .map(|j| &model.joints[j])
            .ok_or_else(|| malformed(format!("the gripper has no joint '{LEFT_FINGER_JOINT}'")))?;
        if model.joint_index(RIGHT_FINGER_JOINT).is_none() {
            return Err(malformed(format!(
                "the gripper has no joint '{RIGHT_FINGER_JOINT}'"
            )));
        }
        let finger_travel_m = joint.limits.map(|l| l.upper).unwrap_or(0.0);
        if !(finger_travel_m.is_finite() && finger_travel_m > 0.0) {
            return Err(malformed(format!(
                "'{LEFT_FINGER_JOINT}' needs a positive upper limit (the finger's travel), not {finger_travel_m}"
            )));
        }
        let tool_tip_m = (model.link_index(TOOL_TIP_LINK))
            .and_then(|l| model.joints.iter().find(|j| j.child == l))
            .map(|j| j.parent_from_joint.translation.z)
            .ok_or_else(|| malformed(format!("the gripper has no link '{TOOL_TIP_LINK}'")))?;
        // The finger's outward direction (the way its travel opens) in the finger's own frame.
        let outward = joint.axis.into_inner();
        let finger = &model.links[joint.child];
        let along = |c: &Collision| {
            let centre = c.link_from_collision.translation.vector.dot(&outward);
            let half = half_extent(c, &outward);
            (centre - half, centre + half)
        };
        let pad = (finger.collisions.iter())
            .min_by(|a, b| along(a).0.total_cmp(&along(b).0))
            .ok_or_else(|| malformed(format!("finger link '{}' has no collision", finger.name)))?;
        let outer_m = (finger.collisions.iter())
            .map(|c| along(c).1)
            .fold(f64::NEG_INFINITY, f64::max);
        let across = Vector3::z().cross(&outward);
        let palm = &model.links[model.root];
        let lowest = (palm.collisions.iter())
            .max_by(|a, b| lowest_z(a).total_cmp(&lowest_z(b)))
            .ok_or_else(|| malformed(format!("palm link '{}' has no collision", palm.name)))?;
        let palm_above_tip_m = tool_tip_m - lowest_z(lowest);
        let geometry = Self {
            finger_travel_m,
            finger_outer_m: finger_travel_m + outer_m,
            pad_width_m: 2.0 * half_extent(pad, &across),
            pad_half_height_m: half_extent(pad, &Vector3::z()),
            tool_tip_m,
            palm_above_tip_m,
            palm_bottom_length_m: 2.0 * half_extent(lowest, &outward),
            palm_bottom_width_m: 2.0 * half_extent(lowest, &across),
        };
        if !(geometry.pad_half_height_m > 0.0 && geometry.pad_width_m > 0.0) {
            return Err(malformed(format!(
                "the finger pad has no extent ({geometry:?})"
            )));
        }
        Ok(geometry)
    }

    /// The tool tip never goes lower than this, so the pads stay clear of the tote floor (m).
    pub fn min_tool_tip_z_m(&self) -> f64 {
        TOTE_FLOOR_TOP_M + self.pad_half_height_m + FLOOR_CLEARANCE_M
    }

    /// Where the tool tip goes for a grasp whose homework height is `grasp_z_m`: never below
    /// [`Self::min_tool_tip_z_m`]. The grasp sequence and the oracle's clearance checks share it.
    pub fn tool_tip_z(&self, grasp_z_m: f64) -> f64 {
        grasp_z_m.max(self.min_tool_tip_z_m())
    }
}

#[cfg(test)]
impl GripperGeometry {
    /// The shipped gripper's dimensions, read from its URDF (for the planners' tests).
    pub(crate) fn shipped() -> Self {
        crate::scene::Workcell::load(&crate::scene::object_set::built_in_assets_dir())
            .unwrap()
            .gripper_geometry
    }
}

/// Half the extent of `c`'s shape along `direction` (a unit vector of the link frame), from the
/// shape's own bounds: exact for shapes whose axes lie along the link's.
fn half_extent(c: &Collision, direction: &Vector3<f64>) -> f64 {
    let own = c.shape.aabb_at(&Isometry3::identity());
    let half = (own.max - own.min) / 2.0;
    let d = c.link_from_collision.rotation.inverse() * direction;
    half.x * d.x.abs() + half.y * d.y.abs() + half.z * d.z.abs()
}

/// How far along the approach axis (+z of the flange) the shape reaches (m).
fn lowest_z(c: &Collision) -> f64 {
    c.link_from_collision.translation.z + half_extent(c, &Vector3::z())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_gripper_has_the_2f85_like_dimensions_its_urdf_comment_states() {
        let path = crate::scene::object_set::built_in_assets_dir().join("gripper/gripper.urdf");
        let model = crate::scene::urdf::load_urdf(&path).unwrap();
        let g = GripperGeometry::from_model(&model, path).unwrap();
        // The URDF's comment: 0.0425 m travel a finger (0.085 m opening), pads 0.022 m wide and
        // 0.0375 m tall on the tool tip 0.15 m below the flange, the palm ending 0.06 m above it;
        // the finger bar (8 mm, its centre 10 mm out) ends 14 mm outside the pad's face; the rail
        // is 0.125 x 0.03 m.
        assert_eq!(g.finger_travel_m, 0.0425);
        assert_eq!(g.pad_half_height_m, 0.0375 / 2.0);
        assert_eq!(g.pad_width_m, 0.022);
        assert!((g.tool_tip_m - 0.15).abs() < 1e-12);
        assert!((g.palm_above_tip_m - 0.06).abs() < 1e-12);
        assert!((g.finger_outer_m - 0.0565).abs() < 1e-12);
        assert_eq!(
            (g.palm_bottom_length_m, g.palm_bottom_width_m),
            (0.125, 0.03)
        );
        assert_eq!(g.tool_tip_z(0.0), g.min_tool_tip_z_m());
        assert_eq!(g.tool_tip_z(0.2), 0.2);
    }

    #[test]
    fn a_gripper_without_finger_joints_is_an_error_naming_the_file() {
        let path = crate::scene::object_set::built_in_assets_dir().join("tote/tote.urdf");
        let model = crate::scene::urdf::load_urdf(&path).unwrap();
        let e = GripperGeometry::from_model(&model, path).unwrap_err();
        assert!(
            e.to_string().contains("tote.urdf") && e.to_string().contains(LEFT_FINGER_JOINT),
            "{e}"
        );
    }
}
