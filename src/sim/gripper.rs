//! The parallel-jaw gripper per the physics recipe: kinematic palm on the flange, two dynamic fingers on
//! prismatic impulse joints; the leader is velocity-driven with a force limit, the follower tracks it.

use nalgebra::{Isometry3, Vector3};
use rapier3d::prelude::{
    CoefficientCombineRule, ColliderHandle, ImpulseJointHandle, JointAxis, MotorModel,
    PhysicsWorld, PrismaticJointBuilder, RigidBodyBuilder, RigidBodyHandle,
};

use super::params::*;
use super::{convert, groups, shapes};
use crate::kinematics::chain::{JointPositions, link_poses};
use crate::scene::Model;

/// Upper limit of each finger's travel (m); the opening is twice this.
pub const FINGER_TRAVEL_M: f64 = 0.0425;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GripperCommand {
    Open,
    Close,
}

pub struct Gripper {
    pub palm: RigidBodyHandle,
    /// Leader, follower.
    pub fingers: [RigidBodyHandle; 2],
    joints: [ImpulseJointHandle; 2],
    /// Joint axes in the palm frame.
    axes: [Vector3<f64>; 2],
    pub command: GripperCommand,
    /// The leader's servo target (m of travel).
    target_travel_m: f64,
    pub palm_colliders: Vec<ColliderHandle>,
    pub finger_colliders: [Vec<ColliderHandle>; 2],
    /// Pad centre height below the flange (m).
    pub tool_tip_m: f64,
}

impl Gripper {
    /// Builds the gripper open, with its palm at `world_from_flange`.
    pub fn build(
        world: &mut PhysicsWorld,
        model: &Model,
        world_from_flange: &Isometry3<f64>,
    ) -> Self {
        let index = |name: &str| {
            model
                .joint_index(name)
                .expect("gripper URDF has left/right finger joints")
        };
        let joints_urdf = [index("left_finger_joint"), index("right_finger_joint")];
        let mut open = JointPositions::new();
        open.insert("left_finger_joint".into(), FINGER_TRAVEL_M);
        let poses = link_poses(model, world_from_flange, &open);

        let palm = world.insert_body(
            RigidBodyBuilder::kinematic_position_based().pose(convert::pose(world_from_flange)),
        );
        let mut palm_colliders = Vec::new();
        for c in shapes::colliders_with_mass(
            &shapes::link_shapes(&model.links[model.root]),
            0.5,
            0.5,
            0.0,
        ) {
            palm_colliders
                .push(world.insert_collider(c.collision_groups(groups::arm()), Some(palm)));
        }
        let mut fingers = [palm; 2];
        let mut joints = [ImpulseJointHandle::invalid(); 2];
        let mut finger_colliders: [Vec<ColliderHandle>; 2] = Default::default();
        let mut axes = [Vector3::x(); 2];
        for (k, &j) in joints_urdf.iter().enumerate() {
            let joint = &model.joints[j];
            let link = joint.child;
            let body = world.insert_body(
                RigidBodyBuilder::dynamic()
                    .pose(convert::pose(&poses[link]))
                    .can_sleep(false),
            );
            for c in shapes::colliders_with_mass(
                &shapes::link_shapes(&model.links[link]),
                FINGER_MASS_KG,
                PAD_FRICTION,
                0.0,
            ) {
                let c = c
                    .friction_combine_rule(CoefficientCombineRule::Max)
                    .collision_groups(groups::finger());
                finger_colliders[k].push(world.insert_collider(c, Some(body)));
            }
            // Joint frame: anchored at the joint origin in the palm, at the finger's own origin.
            let axis_in_palm = joint.parent_from_joint.rotation * joint.axis.into_inner();
            axes[k] = axis_in_palm;
            let anchor = joint.parent_from_joint.translation.vector;
            let mut builder = PrismaticJointBuilder::new(convert::vector(&axis_in_palm))
                .local_anchor1(convert::vector(&anchor))
                .local_anchor2(rapier3d::math::Vector::ZERO)
                .limits([0.0, FINGER_TRAVEL_M as f32])
                .motor_model(MotorModel::ForceBased)
                .contacts_enabled(false);
            builder = if k == 0 {
                builder
                    .motor_position(FINGER_TRAVEL_M as f32, LEADER_STIFFNESS, LEADER_DAMPING)
                    .motor_max_force(GRIP_FORCE_N)
            } else {
                builder
                    .motor_position(FINGER_TRAVEL_M as f32, MIMIC_STIFFNESS, MIMIC_DAMPING)
                    .motor_max_force(4.0 * GRIP_FORCE_N)
            };
            joints[k] = world.insert_impulse_joint(palm, body, builder);
            fingers[k] = body;
        }
        let tool_tip_m = model
            .link_index("tool_tip")
            .map(|i| poses[i].translation.vector - world_from_flange.translation.vector)
            .map(|d| d.norm())
            .unwrap_or(0.15);
        Self {
            palm,
            fingers,
            joints,
            axes,
            command: GripperCommand::Open,
            target_travel_m: FINGER_TRAVEL_M,
            palm_colliders,
            finger_colliders,
            tool_tip_m,
        }
    }

    /// Travel of finger `k` from the centre (m), derived from the palm and finger poses.
    pub fn finger_travel_m(&self, world: &PhysicsWorld, k: usize) -> f64 {
        let (Some(palm), Some(finger)) = (
            world.bodies.get(self.palm),
            world.bodies.get(self.fingers[k]),
        ) else {
            return 0.0;
        };
        let palm_pose = convert::to_isometry(palm.position());
        let offset = convert::to_vector3(finger.translation()) - palm_pose.translation.vector;
        offset.dot(&(palm_pose.rotation * self.axes[k]))
    }

    /// Distance between the pads (m).
    pub fn opening_m(&self, world: &PhysicsWorld) -> f64 {
        self.finger_travel_m(world, 0) + self.finger_travel_m(world, 1)
    }

    /// Applies the command to the leader and re-targets the follower at the leader's travel (mimic).
    pub fn control(&mut self, world: &mut PhysicsWorld) {
        let leader = self.finger_travel_m(world, 0) as f32;
        // The leader's servo target sweeps at the finger speed, so the fingers close at that speed and,
        // once blocked, squeeze harder until the force limit.
        let step = FINGER_SPEED_M_S as f64 * DT_S;
        self.target_travel_m = match self.command {
            GripperCommand::Open => (self.target_travel_m + step).min(FINGER_TRAVEL_M),
            GripperCommand::Close => (self.target_travel_m - step).max(0.0),
        };
        if let Some(j) = world.impulse_joints.get_mut(self.joints[0], true) {
            j.data.set_motor_position(
                JointAxis::LinX,
                self.target_travel_m as f32,
                LEADER_STIFFNESS,
                LEADER_DAMPING,
            );
        }
        if let Some(j) = world.impulse_joints.get_mut(self.joints[1], true) {
            j.data
                .set_motor_position(JointAxis::LinX, leader, MIMIC_STIFFNESS, MIMIC_DAMPING);
        }
    }

    /// Moves the palm to `world_from_flange` by the end of the next step.
    pub fn drive(&self, world: &mut PhysicsWorld, world_from_flange: &Isometry3<f64>) {
        if let Some(palm) = world.bodies.get_mut(self.palm) {
            palm.set_next_kinematic_position(convert::pose(world_from_flange));
        }
    }

    /// World poses of the finger bodies.
    pub fn finger_poses(&self, world: &PhysicsWorld) -> [Isometry3<f64>; 2] {
        self.fingers.map(|f| {
            world
                .bodies
                .get(f)
                .map(|b| convert::to_isometry(b.position()))
                .unwrap_or_else(Isometry3::identity)
        })
    }
}
