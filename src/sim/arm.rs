//! The UR5 in the physics world: one kinematic body per link with colliders, following the joint targets.

use nalgebra::Isometry3;
use rapier3d::prelude::{ColliderHandle, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle};

use super::{convert, groups, shapes};
use crate::scene::Model;
use crate::scene::chain::link_poses;
use crate::scene::workcell::arm_positions;

pub struct Arm {
    /// (link index in the robot model, body)
    bodies: Vec<(usize, RigidBodyHandle)>,
    pub joints_rad: [f64; 6],
    flange_link: usize,
    /// Every collider of the arm's links, collected once at build time.
    pub colliders: Vec<ColliderHandle>,
}

impl Arm {
    pub fn build(
        world: &mut PhysicsWorld,
        robot: &Model,
        joints_rad: [f64; 6],
        flange_link: usize,
    ) -> Self {
        let poses = link_poses(robot, &Isometry3::identity(), &arm_positions(&joints_rad));
        let mut bodies = Vec::new();
        let mut colliders = Vec::new();
        for (i, link) in robot.links.iter().enumerate() {
            let link_shapes = shapes::link_shapes(link);
            if link_shapes.is_empty() {
                continue;
            }
            let builder = if i == robot.root {
                RigidBodyBuilder::fixed()
            } else {
                RigidBodyBuilder::kinematic_position_based()
            };
            let body = world.insert_body(builder.pose(convert::pose(&poses[i])));
            for collider in shapes::colliders_with_mass(&link_shapes, 1.0, 0.5, 0.0) {
                colliders.push(
                    world.insert_collider(collider.collision_groups(groups::arm()), Some(body)),
                );
            }
            bodies.push((i, body));
        }
        Self {
            bodies,
            joints_rad,
            flange_link,
            colliders,
        }
    }

    /// Moves every link body to the pose of `joints_rad` by the end of the next step.
    pub fn drive(
        &mut self,
        world: &mut PhysicsWorld,
        robot: &Model,
        joints_rad: [f64; 6],
    ) -> Isometry3<f64> {
        self.joints_rad = joints_rad;
        let poses = link_poses(robot, &Isometry3::identity(), &arm_positions(&joints_rad));
        for &(i, handle) in &self.bodies {
            if i == robot.root {
                continue;
            }
            if let Some(body) = world.bodies.get_mut(handle) {
                body.set_next_kinematic_position(convert::pose(&poses[i]));
            }
        }
        poses[self.flange_link]
    }
}
