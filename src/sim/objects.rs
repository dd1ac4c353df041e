//! Objects in the physics world: seeded spawning as the homework does it, one drop at a time.

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rapier3d::prelude::{ColliderHandle, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle};

use super::{convert, groups, shapes};
use crate::scene::Model;
use crate::scene::workcell::{SPAWN_X_M, SPAWN_Y_M};

/// Spawn height range (m), as in the homework.
pub const SPAWN_Z_M: [f64; 2] = [0.2, 0.7];

/// One object body in the world.
#[derive(Debug, Clone)]
pub struct SimObject {
    pub name: String,
    /// Written to the camera mask (object index + 1).
    pub mask_id: u32,
    pub body: RigidBodyHandle,
    pub colliders: Vec<ColliderHandle>,
    /// Index into the simulator's model list.
    pub model: usize,
}

/// A seeded spawn pose: position in the homework region, roll/pitch/yaw uniform in [-pi, pi].
pub fn spawn_pose(rng: &mut ChaCha8Rng) -> Isometry3<f64> {
    use std::f64::consts::PI;
    let x = rng.random_range(SPAWN_X_M[0]..SPAWN_X_M[1]);
    let y = rng.random_range(SPAWN_Y_M[0]..SPAWN_Y_M[1]);
    let z = rng.random_range(SPAWN_Z_M[0]..SPAWN_Z_M[1]);
    let roll = rng.random_range(-PI..PI);
    let pitch = rng.random_range(-PI..PI);
    let yaw = rng.random_range(-PI..PI);
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

/// Inserts `model` as a dynamic body at `pose` with its URDF mass, friction and restitution.
pub fn insert_object(
    world: &mut PhysicsWorld,
    model: &Model,
    pose: &Isometry3<f64>,
    angular_damping_per_s: f32,
) -> (RigidBodyHandle, Vec<ColliderHandle>) {
    let link = &model.links[model.root];
    // Rapier has no rolling resistance: a little angular damping stops cans rolling forever.
    let body = world.insert_body(
        RigidBodyBuilder::dynamic()
            .pose(convert::pose(pose))
            .ccd_enabled(true)
            .angular_damping(angular_damping_per_s),
    );
    let mass = model.mass_kg().max(0.01);
    let friction = link.contact.lateral_friction.unwrap_or(0.8);
    let restitution = link.contact.restitution.unwrap_or(0.0);
    let colliders =
        shapes::colliders_with_mass(&shapes::link_shapes(link), mass, friction, restitution)
            .into_iter()
            .map(|c| world.insert_collider(c.collision_groups(groups::object()), Some(body)))
            .collect();
    (body, colliders)
}
