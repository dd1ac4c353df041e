//! The only module that names rapier: the physics world with totes, objects, the UR5 and its gripper.

mod arm;
pub mod convert;
mod gripper;
mod groups;
mod hold;
pub mod objects;
pub mod outcome;
mod pad_contact;
pub mod params;
mod shapes;
pub mod task;

use nalgebra::{Isometry3, Point3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rapier3d::prelude::{ColliderHandle, PhysicsWorld, RigidBodyBuilder};

use self::arm::Arm;
use self::gripper::Gripper;
pub use self::gripper::GripperCommand;
use self::objects::{SimObject, insert_object, spawn_pose};
pub use self::params::PhysicsParams;
use crate::kinematics::ur5;
use crate::scene::chain::{JointPositions, link_poses};
use crate::scene::snapshot::BACKGROUND_MASK_ID;
use crate::scene::workcell::{TOTE_FLOOR_TOP_M, Tote};
use crate::scene::{Model, SceneSnapshot, Workcell};

/// Two shapes at most this far apart touch (m): a real contact, not one of the solver's
/// speculative contacts that reach out to its prediction distance.
pub const TOUCH_DISTANCE_M: f64 = 0.001;

/// Where objects are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct ObjectCounts {
    pub in_tote_1: usize,
    pub in_tote_2: usize,
    pub elsewhere: usize,
}

/// What spawning found.
#[derive(Debug, Clone, PartialEq)]
pub struct SpawnReport {
    /// Names of objects that did not come to rest within the time bound.
    pub never_rested: Vec<String>,
    /// Names of objects that ended outside tote 1.
    pub out_of_tote: Vec<String>,
    pub steps: u64,
}

#[derive(Debug, thiserror::Error)]
pub enum SimError {
    #[error("object '{name}' is not among the loaded models ({known})")]
    UnknownObject { name: String, known: String },
    #[error("there is no object {index} (the scene has {known})")]
    NoSuchObject { index: usize, known: usize },
    #[error("the robot model has no link '{0}'")]
    MissingLink(String),
    #[error(transparent)]
    Scene(#[from] crate::scene::SceneError),
}

/// The simulated workcell. Every reset rebuilds the world from scratch, so a seed alone fixes the result.
pub struct Sim {
    world: PhysicsWorld,
    workcell: Workcell,
    models: Vec<Model>,
    objects: Vec<SimObject>,
    arm: Arm,
    gripper: Gripper,
    flange_link: usize,
    steps: u64,
    /// Which objects lay outside both totes when [`Sim::objects_crossing_tote_bounds`] last looked.
    outside_totes: Vec<bool>,
    physics: PhysicsParams,
}

fn new_world(physics: &PhysicsParams) -> PhysicsWorld {
    let mut world = PhysicsWorld::new();
    world.gravity = rapier3d::math::Vector::new(0.0, 0.0, -9.81);
    let p = &mut world.integration_parameters;
    p.dt = physics.dt_s as f32;
    p.num_solver_iterations = physics.solver_iterations;
    // Stale recycled contacts let pads sink or stick.
    p.contact_recycling = false;
    p.contact_softness.natural_frequency = physics.contact_natural_frequency_hz;
    // length_unit is 1 (metres), so the normalised cap is in m/s.
    p.normalized_max_corrective_velocity = physics.max_corrective_velocity_m_s;
    world
}

impl Sim {
    /// A simulator over the workcell in `assets` that can spawn the objects `names` of `set` (each
    /// loaded once, however often it is named), with the physics recipe `physics`.
    pub fn for_objects(
        assets: &std::path::Path,
        set: &crate::scene::ObjectSet,
        names: &[String],
        physics: PhysicsParams,
    ) -> Result<Self, SimError> {
        let workcell = Workcell::load(assets)?;
        let mut models: Vec<Model> = Vec::new();
        for name in names {
            if !models.iter().any(|m| &m.name == name) {
                models.push(set.load(name)?);
            }
        }
        Self::with_physics(workcell, models, physics)
    }

    /// A simulator over `workcell` that can spawn any of `models` (objects, by their URDF name),
    /// with the shipped physics recipe.
    pub fn new(workcell: Workcell, models: Vec<Model>) -> Result<Self, SimError> {
        Self::with_physics(workcell, models, PhysicsParams::default())
    }

    /// [`Sim::new`] with the physics recipe `physics`.
    pub fn with_physics(
        workcell: Workcell,
        models: Vec<Model>,
        physics: PhysicsParams,
    ) -> Result<Self, SimError> {
        let flange_link = workcell
            .robot
            .link_index(ur5::FLANGE_LINK)
            .ok_or_else(|| SimError::MissingLink(ur5::FLANGE_LINK.into()))?;
        let (world, arm, gripper) = Self::build_static(&workcell, flange_link, &physics);
        Ok(Self {
            world,
            workcell,
            models,
            objects: Vec::new(),
            arm,
            gripper,
            flange_link,
            steps: 0,
            outside_totes: Vec::new(),
            physics,
        })
    }

    /// The physics recipe this simulator runs.
    pub fn physics(&self) -> &PhysicsParams {
        &self.physics
    }

    fn build_static(
        workcell: &Workcell,
        flange_link: usize,
        physics: &PhysicsParams,
    ) -> (PhysicsWorld, Arm, Gripper) {
        let mut world = new_world(physics);
        let none = JointPositions::new();
        let mut fixed = |model: &Model, pose: Isometry3<f64>| {
            let poses = link_poses(model, &pose, &none);
            for (link, link_pose) in model.links.iter().zip(&poses) {
                let link_shapes = shapes::link_shapes(link);
                if link_shapes.is_empty() {
                    continue;
                }
                let body =
                    world.insert_body(RigidBodyBuilder::fixed().pose(convert::pose(link_pose)));
                let friction = link.contact.lateral_friction.unwrap_or(0.8);
                for c in shapes::colliders_with_mass(&link_shapes, 1.0, friction, 0.0) {
                    world.insert_collider(c.collision_groups(groups::fixed()), Some(body));
                }
            }
        };
        fixed(&workcell.ground, Isometry3::identity());
        for tote in [Tote::One, Tote::Two] {
            let c = tote.centre();
            fixed(&workcell.tote, Isometry3::translation(c.x, c.y, c.z));
        }
        let arm = Arm::build(
            &mut world,
            &workcell.robot,
            ur5::HOME_JOINTS_RAD,
            flange_link,
        );
        let flange = link_poses(
            &workcell.robot,
            &Isometry3::identity(),
            &crate::scene::workcell::arm_positions(&ur5::HOME_JOINTS_RAD),
        )[flange_link];
        let gripper = Gripper::build(
            &mut world,
            &workcell.gripper,
            &workcell.gripper_geometry,
            &flange,
            physics,
        );
        (world, arm, gripper)
    }

    /// Rebuilds the world and drops `names` into tote 1 one at a time with `seed`, settling after each.
    pub fn reset(&mut self, seed: u64, names: &[String]) -> Result<SpawnReport, SimError> {
        let mut indices = Vec::with_capacity(names.len());
        for name in names {
            let i = self
                .models
                .iter()
                .position(|m| &m.name == name)
                .ok_or_else(|| SimError::UnknownObject {
                    name: name.clone(),
                    known: self
                        .models
                        .iter()
                        .map(|m| m.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", "),
                })?;
            indices.push(i);
        }
        let (world, arm, gripper) =
            Self::build_static(&self.workcell, self.flange_link, &self.physics);
        (self.world, self.arm, self.gripper) = (world, arm, gripper);
        self.objects.clear();
        self.outside_totes.clear();
        self.steps = 0;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for (k, &model) in indices.iter().enumerate() {
            let pose = spawn_pose(&mut rng);
            let (body, colliders) = insert_object(
                &mut self.world,
                &self.models[model],
                &pose,
                self.physics.object_angular_damping_per_s,
            );
            self.objects.push(SimObject {
                name: self.models[model].name.clone(),
                mask_id: k as u32 + 1,
                body,
                colliders,
                model,
            });
            self.settle(self.physics.settle_one_max_s);
            self.redrop_objects_out_of_tote(&mut rng);
        }
        self.settle(self.physics.settle_all_max_s);
        self.redrop_objects_out_of_tote(&mut rng);
        let never_rested: Vec<String> = self
            .objects
            .iter()
            .filter(|o| !self.is_at_rest(o))
            .map(|o| o.name.clone())
            .collect();
        for o in self.objects.iter().filter(|o| !self.is_at_rest(o)) {
            let b = &self.world.bodies[o.body];
            tracing::debug!(object = %o.name, linvel = b.linvel().length(), angvel = b.angvel().length(), "still moving");
        }
        for name in &never_rested {
            tracing::warn!(object = %name, seed, "object did not come to rest while spawning");
        }
        let out_of_tote = self
            .objects
            .iter()
            .filter(|o| !Tote::One.contains(&self.object_position(o)))
            .map(|o| o.name.clone())
            .collect();
        Ok(SpawnReport {
            never_rested,
            out_of_tote,
            steps: self.steps,
        })
    }

    /// Drops again, from fresh spawn poses, any object that bounced out of tote 1 while spawning, so
    /// a bin starts with every object in the tote and "lost" counts only what the robot did.
    fn redrop_objects_out_of_tote(&mut self, rng: &mut ChaCha8Rng) {
        for _ in 0..self.physics.max_spawn_redrops {
            let out: Vec<usize> = (0..self.objects.len())
                .filter(|&i| !Tote::One.contains(&self.object_position(&self.objects[i])))
                .collect();
            if out.is_empty() {
                return;
            }
            for i in out {
                let pose = spawn_pose(rng);
                tracing::debug!(object = %self.objects[i].name, "fell out of tote 1 while spawning: dropped again");
                if let Some(b) = self.world.bodies.get_mut(self.objects[i].body) {
                    b.set_position(convert::pose(&pose), true);
                    b.set_linvel(Default::default(), true);
                    b.set_angvel(Default::default(), true);
                }
                self.settle(self.physics.settle_one_max_s);
            }
        }
    }

    /// Removes every object.
    pub fn remove_objects(&mut self) {
        self.gripper.release_hold(&mut self.world);
        for o in self.objects.drain(..) {
            self.world.remove_body_with_colliders(o.body, true);
        }
    }

    fn is_at_rest(&self, o: &SimObject) -> bool {
        let Some(b) = self.world.bodies.get(o.body) else {
            return true;
        };
        b.is_sleeping()
            || (b.linvel().length() as f64) < self.physics.rest_linear_m_s
                && (b.angvel().length() as f64) < self.physics.rest_angular_rad_s
    }

    /// Steps until every object is at rest for a short while; false if `max_s` ran out first.
    pub fn settle(&mut self, max_s: f64) -> bool {
        let dt_s = self.physics.dt_s;
        let max_steps = (max_s / dt_s).ceil() as u64;
        let needed = (0.1 / dt_s) as u32; // at rest for 0.1 s
        let mut calm = 0;
        for _ in 0..max_steps {
            self.step();
            if self.objects.iter().all(|o| self.is_at_rest(o)) {
                calm += 1;
                if calm >= needed {
                    return true;
                }
            } else {
                calm = 0;
            }
        }
        false
    }

    /// One physics step: the arm and palm move to their targets, the fingers follow their motors,
    /// and the pads' friction hold follows what they squeeze.
    pub fn step(&mut self) {
        self.gripper.control(&mut self.world, &self.physics);
        let held = self.gripper.held_body();
        let hooks = pad_contact::PadContactHooks {
            min_effective_mass_kg: self.physics.pad_contact_min_effective_mass_kg,
            stiffened_depth_m: self.physics.pad_contact_stiffened_depth_m,
            ramp: held.map_or(1.0, |(_, age_steps)| {
                pad_contact::ramp(
                    age_steps as f64 * self.physics.dt_s,
                    self.physics.pad_contact_ramp_s as f64,
                )
            }),
            held_body: held.map(|(body, _)| body),
        };
        self.world.step_with_events(&hooks, &());
        self.gripper
            .update_hold(&mut self.world, &self.objects, &self.physics);
        self.steps += 1;
    }

    /// The object the pads hold by friction (both squeeze it), if any.
    pub fn held_object(&self) -> Option<usize> {
        self.gripper.held_object()
    }

    /// Sets the arm's joint target for the next step (the palm follows the flange).
    pub fn drive_arm(&mut self, joints_rad: [f64; 6]) {
        let flange = self
            .arm
            .drive(&mut self.world, &self.workcell.robot, joints_rad);
        self.gripper.drive(&mut self.world, &flange);
    }

    pub fn set_gripper(&mut self, command: GripperCommand) {
        self.gripper.command = command;
    }

    pub fn arm_joints(&self) -> [f64; 6] {
        self.arm.joints_rad
    }

    /// World poses of the two finger bodies (leader, follower).
    pub fn finger_poses(&self) -> [Isometry3<f64>; 2] {
        self.gripper.finger_poses(&self.world)
    }

    pub fn gripper_opening_m(&self) -> f64 {
        self.gripper.opening_m(&self.world)
    }

    /// Distance from the flange to the tool tip (pad centres), m.
    pub fn tool_tip_m(&self) -> f64 {
        self.gripper.tool_tip_m
    }

    pub fn steps(&self) -> u64 {
        self.steps
    }

    pub fn time_s(&self) -> f64 {
        self.steps as f64 * self.physics.dt_s
    }

    pub fn objects(&self) -> &[SimObject] {
        &self.objects
    }

    /// The name of the object drawn into the camera mask as `mask_id` (0, the background, is none).
    pub fn object_name_for_mask(&self, mask_id: u32) -> Option<&str> {
        (self.objects.iter())
            .find(|o| mask_id != 0 && o.mask_id == mask_id)
            .map(|o| o.name.as_str())
    }

    pub fn workcell(&self) -> &Workcell {
        &self.workcell
    }

    pub fn object_pose(&self, o: &SimObject) -> Isometry3<f64> {
        self.world
            .bodies
            .get(o.body)
            .map(|b| convert::to_isometry(b.position()))
            .unwrap_or_else(Isometry3::identity)
    }

    /// Puts object `index` at `pose` (world), at rest: for scenes set up by hand (tests, debugging).
    pub fn set_object_pose(&mut self, index: usize, pose: &Isometry3<f64>) -> Result<(), SimError> {
        let known = self.objects.len();
        let body = (self.objects.get(index).map(|o| o.body))
            .and_then(|b| self.world.bodies.get_mut(b))
            .ok_or(SimError::NoSuchObject { index, known })?;
        body.set_position(convert::pose(pose), true);
        body.set_linvel(Default::default(), true);
        body.set_angvel(Default::default(), true);
        Ok(())
    }

    pub fn object_position(&self, o: &SimObject) -> Point3<f64> {
        Point3::from(self.object_pose(o).translation.vector)
    }

    /// The objects that left both totes (sideways, or down through a floor) or came back into one
    /// since the last call, with whether they are now outside; an object seen for the first time
    /// counts as having been inside. For debug logs of how objects get lost.
    pub fn objects_crossing_tote_bounds(&mut self) -> Vec<(usize, bool)> {
        let mut crossed = Vec::new();
        for (i, o) in self.objects.iter().enumerate() {
            let p = self.object_position(o);
            let outside = (!Tote::One.is_over(&p) && !Tote::Two.is_over(&p))
                || p.z < TOTE_FLOOR_TOP_M - 0.005;
            if self.outside_totes.len() <= i {
                self.outside_totes.push(false);
            }
            if self.outside_totes[i] != outside {
                self.outside_totes[i] = outside;
                crossed.push((i, outside));
            }
        }
        crossed
    }

    /// Linear speed of an object's body (m/s).
    pub fn object_speed_m_s(&self, o: &SimObject) -> f64 {
        self.world.bodies[o.body].linvel().length() as f64
    }

    /// Raw bits of every object's pose (for determinism checks): x, y, z, qx, qy, qz, qw as f32 bits.
    pub fn pose_bits(&self) -> Vec<[u32; 7]> {
        self.objects
            .iter()
            .map(|o| {
                let b = &self.world.bodies[o.body];
                let (t, q) = (b.translation(), b.rotation());
                [t.x, t.y, t.z, q.x, q.y, q.z, q.w].map(f32::to_bits)
            })
            .collect()
    }

    pub fn counts(&self) -> ObjectCounts {
        let mut c = ObjectCounts::default();
        for o in &self.objects {
            match self.tote_of(o) {
                Some(Tote::One) => c.in_tote_1 += 1,
                Some(Tote::Two) => c.in_tote_2 += 1,
                None => c.elsewhere += 1,
            }
        }
        c
    }

    /// Names of the objects in tote 1 and of those outside both totes, in spawn order.
    pub fn names_left_and_lost(&self) -> (Vec<String>, Vec<String>) {
        let named = |tote| {
            (self.objects.iter())
                .filter(|o| self.tote_of(o) == tote)
                .map(|o| o.name.clone())
                .collect()
        };
        (named(Some(Tote::One)), named(None))
    }

    /// The tote an object is in, if any.
    fn tote_of(&self, o: &SimObject) -> Option<Tote> {
        let p = self.object_position(o);
        [Tote::One, Tote::Two].into_iter().find(|t| t.contains(&p))
    }

    /// Lowest point of an object's colliders (m), from their world bounding boxes.
    pub fn object_min_z(&self, o: &SimObject) -> f64 {
        o.colliders
            .iter()
            .filter_map(|&c| self.world.colliders.get(c))
            .map(|c| c.compute_aabb().mins.z as f64)
            .fold(f64::INFINITY, f64::min)
    }

    /// Whether any object pose or velocity is not finite.
    pub fn has_nan(&self) -> bool {
        self.objects.iter().any(|o| {
            let b = &self.world.bodies[o.body];
            !(b.translation().is_finite() && b.rotation().is_finite() && b.linvel().is_finite())
        })
    }

    /// The object held between the pads, if any: touching both fingers.
    pub fn object_between_pads(&self) -> Option<usize> {
        let touching = |o: &SimObject, fingers: &[ColliderHandle]| {
            o.colliders.iter().any(|&oc| {
                fingers.iter().any(|&fc| {
                    self.world
                        .narrow_phase
                        .contact_pair(oc, fc)
                        .is_some_and(|p| p.has_any_active_contact())
                })
            })
        };
        self.objects.iter().position(|o| {
            touching(o, &self.gripper.finger_colliders[0])
                && touching(o, &self.gripper.finger_colliders[1])
        })
    }

    /// Human-readable list of finger-object contacts (finger, finger part, object part, points, impulse), for debugging.
    pub fn finger_contact_report(&self) -> String {
        let mut out = String::new();
        for (k, fingers) in self.gripper.finger_colliders.iter().enumerate() {
            for (fi, &fc) in fingers.iter().enumerate() {
                for pair in self.world.narrow_phase.contact_pairs_with(fc) {
                    if pair.total_impulse_magnitude() > 1e-4 {
                        let other = if pair.collider1 == fc {
                            pair.collider2
                        } else {
                            pair.collider1
                        };
                        let parent = self.world.colliders.get(other).and_then(|c| c.parent());
                        let z = parent
                            .and_then(|b| self.world.bodies.get(b))
                            .map(|b| b.translation().z);
                        out += &format!(
                            "finger {k} part {fi} pushes collider {other:?} of body at z {z:?}: impulse {:.4}\n",
                            pair.total_impulse_magnitude()
                        );
                    }
                }
                for o in &self.objects {
                    for (oi, &oc) in o.colliders.iter().enumerate() {
                        if let Some(pair) = self.world.narrow_phase.contact_pair(oc, fc) {
                            let points: usize =
                                pair.manifolds().iter().map(|m| m.points.len()).sum();
                            out += &format!(
                                "finger {k} part {fi} - {} part {oi}: active {} points {points} impulse {:.3}\n",
                                o.name,
                                pair.has_any_active_contact(),
                                pair.total_impulse_magnitude()
                            );
                        }
                    }
                }
            }
        }
        out
    }

    /// How hard the arm, the palm and the fingers press objects along the vertical (N): what a
    /// force-limited descent watches. Side contacts (a pad sliding down beside an object) push
    /// sideways and add little.
    pub fn vertical_push_on_objects_n(&self) -> f64 {
        let robot = (self.arm.colliders.iter())
            .chain(&self.gripper.palm_colliders)
            .chain(self.gripper.finger_colliders.iter().flatten());
        let mut impulse_z = 0.0f64;
        for &c in robot {
            for pair in self.world.narrow_phase.contact_pairs_with(c) {
                let other = if pair.collider1 == c {
                    pair.collider2
                } else {
                    pair.collider1
                };
                // The robot touches only objects and the fixed totes and ground (see `groups`).
                let is_object = (self.world.colliders.get(other))
                    .is_some_and(|c| groups::is_object(c.collision_groups()));
                if is_object {
                    impulse_z += convert::to_vector3(pair.total_impulse()).z.abs();
                }
            }
        }
        impulse_z / self.physics.dt_s
    }

    /// Whether the palm or an arm link touches an object (a collision during a move): a contact
    /// point at most [`TOUCH_DISTANCE_M`] apart. The solver's own "active" contacts include
    /// speculative ones up to its prediction distance (2 cm), which would call near misses touches.
    pub fn arm_touches_object(&self) -> bool {
        // Arm and palm colliders only interact with objects (see `groups`), so any contact of
        // theirs is with an object.
        self.arm
            .colliders
            .iter()
            .chain(&self.gripper.palm_colliders)
            .any(|&c| {
                self.world.narrow_phase.contact_pairs_with(c).any(|p| {
                    (p.manifolds().iter())
                        .flat_map(|m| m.points.iter())
                        .any(|point| (point.dist as f64) <= TOUCH_DISTANCE_M)
                })
            })
    }

    /// What presses which object down, and where: one line per robot part and object, with the
    /// vertical force (N) and the highest solver contact point (world z, m). For debugging descents
    /// stopped by [`PhysicsParams::descent_force_limit_n`].
    pub fn vertical_push_report(&self) -> String {
        let parts = (self.arm.colliders.iter().map(|&c| ("arm".to_string(), c)))
            .chain(
                self.gripper
                    .palm_colliders
                    .iter()
                    .map(|&c| ("palm".to_string(), c)),
            )
            .chain(
                (self.gripper.finger_colliders.iter().enumerate())
                    .flat_map(|(k, cs)| cs.iter().map(move |&c| (format!("finger {k}"), c))),
            );
        let mut out = String::new();
        for (what, c) in parts {
            for pair in self.world.narrow_phase.contact_pairs_with(c) {
                let other = if pair.collider1 == c {
                    pair.collider2
                } else {
                    pair.collider1
                };
                let Some(o) = self.objects.iter().find(|o| o.colliders.contains(&other)) else {
                    continue;
                };
                let push_n = convert::to_vector3(pair.total_impulse()).z.abs() / self.physics.dt_s;
                if push_n < 1.0 {
                    continue;
                }
                let top_z = (pair.manifolds().iter())
                    .flat_map(|m| m.data.solver_contacts.iter())
                    .map(|sc| sc.anchor1.z)
                    .fold(f32::NEG_INFINITY, f32::max);
                out += &format!(
                    "{what} presses {} down {push_n:.0} N, contact at z {top_z:.3} m\n",
                    o.name
                );
            }
        }
        out
    }

    /// Which arm or palm collider touches which object, with the collider's height: for debugging
    /// descents that end in a collision. It lists the solver's speculative contacts too, with how
    /// far apart each point is: only those within [`TOUCH_DISTANCE_M`] are touches.
    pub fn arm_contact_report(&self) -> String {
        let mut out = String::new();
        let parts = (self.arm.colliders.iter().map(|c| ("arm", c)))
            .chain(self.gripper.palm_colliders.iter().map(|c| ("palm", c)));
        for (what, &c) in parts {
            for pair in self.world.narrow_phase.contact_pairs_with(c) {
                if !pair.has_any_active_contact() {
                    continue;
                }
                let other = if pair.collider1 == c {
                    pair.collider2
                } else {
                    pair.collider1
                };
                let name = self
                    .objects
                    .iter()
                    .find(|o| o.colliders.contains(&other))
                    .map_or("?", |o| o.name.as_str());
                let Some(col) = self.world.colliders.get(c) else {
                    continue;
                };
                let world_from_collider = convert::to_isometry(col.position());
                let z = world_from_collider.translation.z;
                out += &format!("{what} collider {c:?} (z {z:.4}) near {name}");
                // Where, in the world and in the touching collider's own frame: which side met it.
                let world_from_c1 = (self.world.colliders.get(pair.collider1))
                    .map(|c1| convert::to_isometry(c1.position()));
                for m in pair.manifolds() {
                    for p in &m.points {
                        let Some(w1) = world_from_c1 else { continue };
                        let world = w1 * convert::to_point3(p.local_p1);
                        let local = world_from_collider.inverse() * world;
                        out += &format!(
                            "\n  at world ({:.3}, {:.3}, {:.3}), collider frame ({:.3}, {:.3}, {:.3}), {:.1} mm apart",
                            world.x,
                            world.y,
                            world.z,
                            local.x,
                            local.y,
                            local.z,
                            1e3 * p.dist
                        );
                    }
                }
                out += "\n";
            }
        }
        out
    }

    /// Plain data for the renderer: ground, totes and objects, plus the robot and gripper if asked.
    pub fn snapshot(&self, with_robot: bool) -> SceneSnapshot {
        let mut s = self.workcell.environment_snapshot();
        let none = JointPositions::new();
        for o in &self.objects {
            let model = &self.models[o.model];
            s.add_model(
                model,
                &link_poses(model, &self.object_pose(o), &none),
                o.mask_id,
            );
        }
        if with_robot {
            let robot = &self.workcell.robot;
            let robot_poses = link_poses(
                robot,
                &Isometry3::identity(),
                &crate::scene::workcell::arm_positions(&self.arm.joints_rad),
            );
            s.add_model(robot, &robot_poses, BACKGROUND_MASK_ID);
            // The gripper from its bodies' actual poses.
            let gripper = &self.workcell.gripper;
            let palm = self
                .world
                .bodies
                .get(self.gripper.palm)
                .map(|b| convert::to_isometry(b.position()))
                .unwrap_or_else(Isometry3::identity);
            let mut poses = link_poses(gripper, &palm, &JointPositions::new());
            let fingers = self.gripper.finger_poses(&self.world);
            for (k, name) in ["left_finger_joint", "right_finger_joint"]
                .iter()
                .enumerate()
            {
                if let Some(j) = gripper.joint_index(name) {
                    poses[gripper.joints[j].child] = fingers[k];
                }
            }
            s.add_model(gripper, &poses, BACKGROUND_MASK_ID);
        }
        s
    }
}
