//! Forward kinematics of a URDF model's joint tree, with mimic joints.

use std::collections::HashMap;

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

use super::description::{JointKind, Model};

/// Joint positions by joint name (rad or m); missing joints are at 0, mimic joints follow their leader.
pub type JointPositions = HashMap<String, f64>;

/// The position a joint takes: its own value, or its leader's through the mimic rule.
pub fn joint_position(model: &Model, joint: usize, positions: &JointPositions) -> f64 {
    let j = &model.joints[joint];
    match &j.mimic {
        Some(m) => m.multiplier * positions.get(&m.joint).copied().unwrap_or(0.0) + m.offset,
        None => positions.get(&j.name).copied().unwrap_or(0.0),
    }
}

/// Transform across one joint at position `q`: origin, then the joint's motion about/along its axis.
pub fn joint_transform(model: &Model, joint: usize, q: f64) -> Isometry3<f64> {
    let j = &model.joints[joint];
    let motion = match j.kind {
        JointKind::Fixed => Isometry3::identity(),
        JointKind::Revolute | JointKind::Continuous => Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&j.axis, q),
        ),
        JointKind::Prismatic => Isometry3::from_parts(
            Translation3::from(j.axis.into_inner() * q),
            UnitQuaternion::identity(),
        ),
    };
    j.parent_from_joint * motion
}

/// World pose of every link (indexed like `model.links`) given the root's world pose.
pub fn link_poses(
    model: &Model,
    world_from_root: &Isometry3<f64>,
    positions: &JointPositions,
) -> Vec<Isometry3<f64>> {
    let mut poses: Vec<Option<Isometry3<f64>>> = vec![None; model.links.len()];
    poses[model.root] = Some(*world_from_root);
    // Joints can be listed in any order: sweep until every reachable link is placed.
    let mut changed = true;
    while changed {
        changed = false;
        for (i, j) in model.joints.iter().enumerate() {
            if poses[j.child].is_none()
                && let Some(parent) = poses[j.parent]
            {
                poses[j.child] =
                    Some(parent * joint_transform(model, i, joint_position(model, i, positions)));
                changed = true;
            }
        }
    }
    poses
        .into_iter()
        .map(|p| p.unwrap_or(*world_from_root))
        .collect()
}
