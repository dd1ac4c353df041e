//! The parallel-jaw gripper: a kinematic palm on the flange and two dynamic fingers on prismatic impulse
//! joints, both servoed to one sweeping travel with a force limit (a centred grip, as the 2F-85's
//! linkage gives), and a friction hold on whatever both pads squeeze.

use nalgebra::{Isometry3, Vector3};
use rapier3d::prelude::{
    ActiveHooks, CoefficientCombineRule, ColliderHandle, ImpulseJointHandle, JointAxis, MotorModel,
    PhysicsWorld, PrismaticJointBuilder, RigidBodyBuilder, RigidBodyHandle,
};

use super::hold::{Hold, HoldLimits, PadSqueeze, measure_squeeze};
use super::objects::SimObject;
use super::params::PhysicsParams;
use super::{convert, groups, shapes};
use crate::scene::chain::{JointPositions, link_poses};
use crate::scene::gripper_geometry::{LEFT_FINGER_JOINT, RIGHT_FINGER_JOINT};
use crate::scene::{GripperGeometry, Model};
/// The pads' friction wins over an object's lower one.
const PAD_COMBINE_RULE: CoefficientCombineRule = CoefficientCombineRule::Max;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GripperCommand {
    Open,
    Close,
}

pub struct Gripper {
    pub palm: RigidBodyHandle,
    /// Left, right.
    pub fingers: [RigidBodyHandle; 2],
    joints: [ImpulseJointHandle; 2],
    /// Joint axes in the palm frame.
    axes: [Vector3<f64>; 2],
    pub command: GripperCommand,
    /// Each finger's travel when fully open (m), from the gripper URDF.
    travel_m: f64,
    /// Both fingers' servo target (m of travel).
    target_travel_m: f64,
    pub palm_colliders: Vec<ColliderHandle>,
    pub finger_colliders: [Vec<ColliderHandle>; 2],
    /// Pad centre height below the flange (m).
    pub tool_tip_m: f64,
    /// Friction coefficient of the pads (from the finger links' URDF contact).
    pad_friction: f64,
    /// The friction hold on the object both pads squeeze, if any.
    hold: Option<Hold>,
    /// Closing and blocked: the fingers push with the force limit.
    squeezing: bool,
}

impl Gripper {
    /// Builds the gripper open, with its palm at `world_from_flange`.
    pub fn build(
        world: &mut PhysicsWorld,
        model: &Model,
        geometry: &GripperGeometry,
        world_from_flange: &Isometry3<f64>,
        physics: &PhysicsParams,
    ) -> Self {
        // The workcell checked at load that these joints exist (GripperGeometry::from_model).
        let joints_urdf = [LEFT_FINGER_JOINT, RIGHT_FINGER_JOINT]
            .map(|name| model.joint_index(name).unwrap_or_default());
        // Each finger's travel from closed to fully open (the opening is twice it).
        let travel_m = geometry.finger_travel_m;
        let mut open = JointPositions::new();
        open.insert(LEFT_FINGER_JOINT.into(), travel_m);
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
        let pad_friction = model.links[model.joints[joints_urdf[0]].child]
            .contact
            .lateral_friction
            .unwrap_or(physics.pad_friction);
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
                physics.finger_mass_kg,
                pad_friction,
                0.0,
            ) {
                let c = c
                    .friction_combine_rule(PAD_COMBINE_RULE)
                    .active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS)
                    .collision_groups(groups::finger());
                finger_colliders[k].push(world.insert_collider(c, Some(body)));
            }
            // Joint frame: anchored at the joint origin in the palm, at the finger's own origin.
            let axis_in_palm = joint.parent_from_joint.rotation * joint.axis.into_inner();
            axes[k] = axis_in_palm;
            let anchor = joint.parent_from_joint.translation.vector;
            let builder = PrismaticJointBuilder::new(convert::vector(&axis_in_palm))
                .local_anchor1(convert::vector(&anchor))
                .local_anchor2(rapier3d::math::Vector::ZERO)
                .limits([0.0, travel_m as f32])
                .motor_model(MotorModel::ForceBased)
                .contacts_enabled(false)
                .motor_position(
                    travel_m as f32,
                    physics.finger_servo_stiffness_n_m,
                    physics.finger_servo_damping_n_s_m,
                )
                .motor_max_force(physics.grip_force_n);
            joints[k] = world.insert_impulse_joint(palm, body, builder);
            fingers[k] = body;
        }
        let tool_tip_m = model
            .link_index("tool_tip")
            .map(|i| poses[i].translation.vector - world_from_flange.translation.vector)
            .map(|d| d.norm())
            .unwrap_or(geometry.tool_tip_m);
        Self {
            palm,
            fingers,
            joints,
            axes,
            command: GripperCommand::Open,
            target_travel_m: travel_m,
            travel_m,
            palm_colliders,
            finger_colliders,
            tool_tip_m,
            pad_friction,
            hold: None,
            squeezing: false,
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

    /// Applies the command. Both fingers servo to one travel that sweeps at the finger speed; once
    /// blocked they squeeze with the force limit. A linkage force ties their travels together, as the
    /// 2F-85's linkage does, so the grip is centred on the tool (the first finger to touch pushes the
    /// object to the middle). Opening ends any hold.
    pub fn control(&mut self, world: &mut PhysicsWorld, physics: &PhysicsParams) {
        let step = physics.finger_speed_m_s as f64 * physics.dt_s;
        let travel_m = [0, 1].map(|k| self.finger_travel_m(world, k));
        let mean_travel_m = 0.5 * (travel_m[0] + travel_m[1]);
        self.target_travel_m = match self.command {
            // Opening sweeps from where the fingers are: a sweep that starts from the closing
            // sweep's end (below the fingers) would keep squeezing, then let go slowly, and a
            // light object tilts on the pad that lets go last.
            GripperCommand::Open => {
                (self.target_travel_m.max(mean_travel_m) + step).min(self.travel_m)
            }
            GripperCommand::Close => (self.target_travel_m - step).max(0.0),
        };
        if self.command == GripperCommand::Open {
            self.release_hold(world);
        }
        // The 2F-85 closes at its set speed until the fingers stop short of the requested position
        // (an object), then applies its set force. Here: once the fingers lag the sweep, the servo
        // target jumps beyond the closed stop so the force limit acts at once.
        match self.command {
            GripperCommand::Open => self.squeezing = false,
            GripperCommand::Close => {
                // Blocked: the fingers lag the sweep, or the sweep reached the closed stop with
                // the fingers short of it (an object thinner than twice the lag; closing on
                // nothing, they rest on the stop).
                self.squeezing |= self.target_travel_m < mean_travel_m - physics.finger_stall_lag_m
                    || self.target_travel_m <= 0.0;
            }
        }
        let target_m = if self.squeezing {
            -self.travel_m
        } else {
            self.target_travel_m
        };
        for &joint in &self.joints {
            if let Some(j) = world.impulse_joints.get_mut(joint, true) {
                j.data.set_motor_position(
                    JointAxis::LinX,
                    target_m as f32,
                    physics.finger_servo_stiffness_n_m,
                    physics.finger_servo_damping_n_s_m,
                );
            }
        }
        self.apply_linkage(world, travel_m, physics);
    }

    /// Pushes the fingers (at `travel_m`) towards equal travel with a spring-damper on their
    /// difference (equal and opposite along the closing axis, so it moves the grip, not its squeeze).
    fn apply_linkage(&self, world: &mut PhysicsWorld, travel_m: [f64; 2], physics: &PhysicsParams) {
        let Some(palm) = world.bodies.get(self.palm) else {
            return;
        };
        let palm_rotation = convert::to_isometry(palm.position()).rotation;
        // Each finger's travel rate: its velocity relative to the palm at its own position (the
        // palm's own motion in a swing is no difference between the fingers).
        let speed = [0, 1].map(|k| {
            world.bodies.get(self.fingers[k]).map_or(0.0, |b| {
                let relative = b.linvel() - palm.velocity_at_point(b.translation());
                convert::to_vector3(relative).dot(&(palm_rotation * self.axes[k]))
            })
        });
        let difference_m = travel_m[0] - travel_m[1];
        let difference_m_s = speed[0] - speed[1];
        let force_n = physics.linkage_stiffness_n_m * difference_m
            + physics.linkage_damping_n_s_m * difference_m_s;
        for (k, sign) in [(0, -1.0), (1, 1.0)] {
            let direction = palm_rotation * self.axes[k];
            if let Some(b) = world.bodies.get_mut(self.fingers[k]) {
                b.apply_impulse(
                    convert::vector(&(direction * (sign * force_n * physics.dt_s))),
                    true,
                );
            }
        }
    }

    /// The closing axis in the world frame (unit; from the right finger towards the left one's side).
    fn closing_axis(&self, world: &PhysicsWorld) -> Vector3<f64> {
        world
            .bodies
            .get(self.palm)
            .map(|b| convert::to_isometry(b.position()).rotation * self.axes[0])
            .unwrap_or_else(|| self.axes[0])
    }

    /// How hard the pads press `object`.
    pub fn squeeze(&self, world: &PhysicsWorld, object: &SimObject, dt_s: f64) -> PadSqueeze {
        measure_squeeze(
            world,
            &self.finger_colliders,
            &object.colliders,
            &self.closing_axis(world),
            dt_s,
        )
    }

    /// After a physics step: keeps, caps or ends the hold from the pad forces just measured, or
    /// forms one while closing when both pads press one object with enough force.
    pub fn update_hold(
        &mut self,
        world: &mut PhysicsWorld,
        objects: &[SimObject],
        physics: &PhysicsParams,
    ) {
        let opening_m = self.opening_m(world);
        if let Some(held) = self.held_object() {
            let squeeze = objects
                .get(held)
                .map(|o| self.squeeze(world, o, physics.dt_s))
                .unwrap_or_default();
            tracing::trace!(object = held, ?squeeze, opening_m, "holding");
            if squeeze.both_at_least(physics.hold_release_force_n) {
                let palm = self.palm;
                if let Some(hold) = &mut self.hold {
                    hold.update(world, palm, &squeeze, opening_m, physics.dt_s);
                }
            } else {
                tracing::debug!(
                    object = held,
                    ?squeeze,
                    "the pads no longer squeeze the held object: hold released"
                );
                self.release_hold(world);
            }
            return;
        }
        if self.command != GripperCommand::Close {
            return;
        }
        let attach_n = physics.hold_attach_force_fraction * physics.grip_force_n as f64;
        // Only bodies the first finger touches can be squeezed by both.
        let touched: Vec<RigidBodyHandle> = self.finger_colliders[0]
            .iter()
            .flat_map(|&fc| world.narrow_phase.contact_pairs_with(fc))
            .filter(|pair| pair.has_any_active_contact())
            .filter_map(|pair| {
                let other = if self.finger_colliders[0].contains(&pair.collider1) {
                    pair.collider2
                } else {
                    pair.collider1
                };
                world.colliders.get(other)?.parent()
            })
            .collect();
        let Some((index, object, squeeze)) = objects.iter().enumerate().find_map(|(i, o)| {
            if !touched.contains(&o.body) {
                return None;
            }
            let s = self.squeeze(world, o, physics.dt_s);
            tracing::trace!(object = i, ?s, "squeeze while closing");
            s.both_at_least(attach_n).then_some((i, o, s))
        }) else {
            return;
        };
        let friction = self.friction_on(world, object);
        if !friction.is_finite() {
            return;
        }
        let limits = HoldLimits::new(friction, &squeeze, opening_m);
        let palm_from_grip = Isometry3::translation(0.0, 0.0, self.tool_tip_m);
        if tracing::enabled!(tracing::Level::DEBUG) {
            // Where the object's origin sits in the grip frame (x: closing, z: approach; m).
            let grip_from_object = (world.bodies.get(self.palm))
                .zip(world.bodies.get(object.body))
                .map(|(p, o)| {
                    (convert::to_isometry(p.position()) * palm_from_grip).inverse()
                        * convert::to_isometry(o.position())
                });
            let offset_m = grip_from_object.map(|g| g.translation.vector);
            tracing::debug!(
                object = index,
                ?squeeze,
                ?limits,
                friction,
                opening_m,
                ?offset_m,
                "hold formed"
            );
        }
        let pads: Vec<ColliderHandle> = self.finger_colliders.iter().flatten().copied().collect();
        self.hold = Hold::attach(
            world,
            self.palm,
            palm_from_grip,
            (index, object.body),
            friction,
            &limits,
            &pads,
        );
    }

    /// The pads' friction coefficient on `object`, combined as the contacts combine it.
    fn friction_on(&self, world: &PhysicsWorld, object: &SimObject) -> f64 {
        object
            .colliders
            .iter()
            .filter_map(|&c| world.colliders.get(c))
            .map(|c| {
                CoefficientCombineRule::combine(
                    self.pad_friction as f32,
                    c.friction(),
                    PAD_COMBINE_RULE,
                    c.friction_combine_rule(),
                ) as f64
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Ends the hold, if any (before its object leaves the world).
    pub fn release_hold(&mut self, world: &mut PhysicsWorld) {
        if let Some(hold) = self.hold.take() {
            hold.release(world);
        }
    }

    /// The body the hold carries and the hold's age in steps, if any.
    pub fn held_body(&self) -> Option<(RigidBodyHandle, u32)> {
        self.hold.as_ref().map(|h| (h.body, h.age_steps))
    }

    /// Index of the object the hold carries, if any.
    pub fn held_object(&self) -> Option<usize> {
        self.hold.as_ref().map(|h| h.object)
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
