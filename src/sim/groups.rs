//! Collision groups: who touches whom.

use rapier3d::prelude::{Group, InteractionGroups, InteractionTestMode};

const STATIC: Group = Group::GROUP_1;
const OBJECT: Group = Group::GROUP_2;
const ARM: Group = Group::GROUP_3;
const FINGER: Group = Group::GROUP_4;

/// Ground and totes touch everything dynamic.
pub fn fixed() -> InteractionGroups {
    InteractionGroups::new(STATIC, Group::ALL, InteractionTestMode::And)
}

pub fn object() -> InteractionGroups {
    InteractionGroups::new(OBJECT, Group::ALL, InteractionTestMode::And)
}

/// Arm links and the palm push objects; they never collide with the fingers mounted on them.
pub fn arm() -> InteractionGroups {
    InteractionGroups::new(ARM, OBJECT, InteractionTestMode::And)
}

/// Fingers touch objects and the totes, not the palm and not each other.
pub fn finger() -> InteractionGroups {
    InteractionGroups::new(FINGER, STATIC.union(OBJECT), InteractionTestMode::And)
}

/// Whether a collider with `groups` is part of an object.
pub fn is_object(groups: InteractionGroups) -> bool {
    groups.memberships.contains(OBJECT)
}
