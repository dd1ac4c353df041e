//! Pad friction on a squeezed object as a drift-free hold: a joint from the palm to the object whose
//! force and torque are capped, step by step, at what friction at the two pads could carry.
//!
//! rapier's velocity-level friction lets a held object creep out of the pads during a long carry
//! (Bullet's `friction_anchor` exists for the same reason). While both pads squeeze one object the
//! pads' own contact friction is switched off and this hold carries the tangential load instead:
//! it sticks like static friction up to its caps and slides, re-anchoring where it slid to, beyond
//! them. The caps come from the measured pad forces, so a weak squeeze, a small contact patch or a
//! slippery pair still lets the object slip or turn in the jaw.

use nalgebra::{Isometry3, Point3, Vector3};
use rapier3d::prelude::{
    CoefficientCombineRule, ColliderHandle, GenericJointBuilder, ImpulseJointHandle, JointAxesMask,
    JointAxis, MotorModel, PhysicsWorld, RigidBodyHandle,
};

use super::convert;

/// Contact points are a patch's extremes; the mean lever arm of a uniform pressure over the patch
/// is about this share of theirs (a disc 2/3, a line 1/2, a square about 0.54).
const MEAN_LEVER_FRACTION: f64 = 0.6;
/// Smallest torsional lever arm of a pad (m): rubber pressed with tens of newtons spreads over a
/// few millimetres even on an edge or a curved surface.
const MIN_PATCH_RADIUS_M: f64 = 0.003;
/// Stiffness (1/s^2) and damping (1/s) of the hold's stick, as accelerations: 0.1 mm of sag under 1 g.
const STICK_STIFFNESS: f32 = 1.0e5;
const STICK_DAMPING: f32 = 630.0;
/// A motor at this share of its cap is sliding: the hold re-anchors where the object now is.
const SLIDING_SHARE: f32 = 0.98;

/// How hard each pad presses an object, and over how wide a patch.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PadSqueeze {
    /// Normal force of each finger on the object along the closing axis (N).
    pub normal_n: [f64; 2],
    /// Mean torsional lever arm of each finger's contact patch about its centre (m).
    pub patch_radius_m: [f64; 2],
}

impl PadSqueeze {
    /// Whether both pads press with at least `force_n`.
    pub fn both_at_least(&self, force_n: f64) -> bool {
        self.normal_n.iter().all(|&n| n >= force_n)
    }
}

/// What friction at the two pads can carry, in the grip frame (x: closing axis, z: approach axis).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoldLimits {
    /// Force along each pad-plane axis (y, z), N: friction times the sum of the pad forces.
    pub tangential_n: f64,
    /// Torque about the closing axis, N m: the pads' torsional friction.
    pub torsion_nm: f64,
    /// Torque about each pad-plane axis, N m: opposite friction forces at the two pads, the
    /// opening apart.
    pub couple_nm: f64,
}

impl HoldLimits {
    /// The caps for friction coefficient `friction`, `squeeze` and the pads `opening_m` apart. Each
    /// axis is capped on its own (a box inside which the friction cone is inscribed: a load on a
    /// diagonal of two axes can reach up to 1.41 times one cap).
    pub fn new(friction: f64, squeeze: &PadSqueeze, opening_m: f64) -> Self {
        let [n0, n1] = squeeze.normal_n.map(|n| n.max(0.0));
        let [r0, r1] = squeeze.patch_radius_m;
        Self {
            tangential_n: friction * (n0 + n1),
            torsion_nm: friction * (n0 * r0 + n1 * r1),
            couple_nm: friction * n0.min(n1) * opening_m.max(0.0),
        }
    }

    fn per_axis(&self) -> [(JointAxis, f32); 5] {
        [
            (JointAxis::LinY, self.tangential_n as f32),
            (JointAxis::LinZ, self.tangential_n as f32),
            (JointAxis::AngX, self.torsion_nm as f32),
            (JointAxis::AngY, self.couple_nm as f32),
            (JointAxis::AngZ, self.couple_nm as f32),
        ]
    }
}

/// Measures how hard the fingers (`finger_colliders[k]` for finger k) press an object made of
/// `object_colliders`, along `closing_axis` (world, unit).
pub fn measure_squeeze(
    world: &PhysicsWorld,
    finger_colliders: &[Vec<ColliderHandle>; 2],
    object_colliders: &[ColliderHandle],
    closing_axis: &Vector3<f64>,
    dt_s: f64,
) -> PadSqueeze {
    let mut squeeze = PadSqueeze::default();
    for (k, fingers) in finger_colliders.iter().enumerate() {
        let mut impulse = 0.0;
        let mut points: Vec<Point3<f64>> = Vec::new();
        for &fc in fingers {
            for &oc in object_colliders {
                let Some(pair) = world.narrow_phase.contact_pair(fc, oc) else {
                    continue;
                };
                impulse += convert::to_vector3(pair.total_impulse())
                    .dot(closing_axis)
                    .abs();
                let Some(c1) = world.colliders.get(pair.collider1) else {
                    continue;
                };
                let c1_pose = convert::to_isometry(c1.position());
                for m in pair.manifolds() {
                    for p in m.points.iter().filter(|p| p.data.impulse > 0.0) {
                        points.push(c1_pose * convert::to_point3(p.local_p1));
                    }
                }
            }
        }
        squeeze.normal_n[k] = impulse / dt_s;
        squeeze.patch_radius_m[k] = patch_radius_m(&points, closing_axis);
    }
    squeeze
}

/// Mean torsional lever arm (m) of a patch whose extreme points are `points`, about the patch
/// centre and `normal`.
pub fn patch_radius_m(points: &[Point3<f64>], normal: &Vector3<f64>) -> f64 {
    if points.is_empty() {
        return MIN_PATCH_RADIUS_M;
    }
    let centre = points.iter().map(|p| p.coords).sum::<Vector3<f64>>() / points.len() as f64;
    let mean = points
        .iter()
        .map(|p| {
            let d = p.coords - centre;
            (d - normal * d.dot(normal)).norm()
        })
        .sum::<f64>()
        / points.len() as f64;
    (MEAN_LEVER_FRACTION * mean).max(MIN_PATCH_RADIUS_M)
}

/// A hold on one object.
pub struct Hold {
    /// Index of the held object in the simulator's list.
    pub object: usize,
    pub body: RigidBodyHandle,
    joint: ImpulseJointHandle,
    /// Friction coefficient of the pads on this object.
    friction: f64,
    /// The grip frame (pad centre, palm axes) in the palm frame.
    palm_from_grip: Isometry3<f64>,
    /// The pads' friction before the hold switched it off.
    pad_friction: Vec<(ColliderHandle, f32, CoefficientCombineRule)>,
    /// Physics steps since the hold formed.
    pub age_steps: u32,
}

impl Hold {
    /// Holds `body` (object `object`) where it sits now relative to the palm, with `friction` and
    /// the caps of `limits`; switches the pad contact friction (`pads`) off meanwhile.
    pub fn attach(
        world: &mut PhysicsWorld,
        palm: RigidBodyHandle,
        palm_from_grip: Isometry3<f64>,
        (object, body): (usize, RigidBodyHandle),
        friction: f64,
        limits: &HoldLimits,
        pads: &[ColliderHandle],
    ) -> Option<Self> {
        let world_from_palm = convert::to_isometry(world.bodies.get(palm)?.position());
        let world_from_object = convert::to_isometry(world.bodies.get(body)?.position());
        let object_from_grip = world_from_object.inverse() * world_from_palm * palm_from_grip;
        let mut builder = GenericJointBuilder::new(JointAxesMask::empty())
            .local_frame1(convert::pose(&palm_from_grip))
            .local_frame2(convert::pose(&object_from_grip));
        for (axis, cap) in limits.per_axis() {
            builder = builder
                .motor_model(axis, MotorModel::AccelerationBased)
                .motor_position(axis, 0.0, STICK_STIFFNESS, STICK_DAMPING)
                .motor_max_force(axis, cap);
        }
        let joint = world.insert_impulse_joint(palm, body, builder.build());
        let mut pad_friction = Vec::with_capacity(pads.len());
        for &pad in pads {
            if let Some(c) = world.colliders.get_mut(pad) {
                pad_friction.push((pad, c.friction(), c.friction_combine_rule()));
                c.set_friction(0.0);
                // The highest-priority rule, so the object's own rule cannot bring friction back.
                c.set_friction_combine_rule(CoefficientCombineRule::GeometricMean);
            }
        }
        Some(Self {
            object,
            body,
            joint,
            friction,
            palm_from_grip,
            pad_friction,
            age_steps: 0,
        })
    }

    /// After a step: caps the hold at what `squeeze` can carry next step, and re-anchors it where
    /// the object slid to if any axis was at its cap.
    pub fn update(
        &mut self,
        world: &mut PhysicsWorld,
        palm: RigidBodyHandle,
        squeeze: &PadSqueeze,
        opening_m: f64,
        dt_s: f64,
    ) {
        self.age_steps = self.age_steps.saturating_add(1);
        let limits = HoldLimits::new(self.friction, squeeze, opening_m);
        let Some(joint) = world.impulse_joints.get(self.joint) else {
            return;
        };
        let dt = dt_s as f32;
        let sliding = limits.per_axis().iter().any(|&(axis, _)| {
            joint
                .data
                .motor(axis)
                .is_some_and(|m| m.impulse.abs() >= SLIDING_SHARE * m.max_force * dt)
        });
        // Only a sliding hold needs the bodies' poses: it re-anchors where the object slid to.
        let anchor = sliding.then(|| self.current_anchor(world, palm)).flatten();
        let Some(joint) = world.impulse_joints.get_mut(self.joint, false) else {
            return;
        };
        for (axis, cap) in limits.per_axis() {
            joint.data.set_motor_max_force(axis, cap);
        }
        if let Some(object_from_grip) = anchor {
            joint
                .data
                .set_local_frame2(convert::pose(&object_from_grip));
        }
    }

    /// The grip frame in the object's frame as the bodies stand now.
    fn current_anchor(
        &self,
        world: &PhysicsWorld,
        palm: RigidBodyHandle,
    ) -> Option<Isometry3<f64>> {
        let world_from_palm = convert::to_isometry(world.bodies.get(palm)?.position());
        let world_from_object = convert::to_isometry(world.bodies.get(self.body)?.position());
        Some(world_from_object.inverse() * world_from_palm * self.palm_from_grip)
    }

    /// Ends the hold and gives the pads their friction back.
    pub fn release(self, world: &mut PhysicsWorld) {
        world.remove_impulse_joint(self.joint);
        for (pad, friction, rule) in self.pad_friction {
            if let Some(c) = world.colliders.get_mut(pad) {
                c.set_friction(friction);
                c.set_friction_combine_rule(rule);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_follow_coulomb_friction_at_two_pads() {
        // 100 N on each pad, friction 0.8, patches of 5 and 10 mm, pads 40 mm apart.
        let squeeze = PadSqueeze {
            normal_n: [100.0, 100.0],
            patch_radius_m: [0.005, 0.010],
        };
        let l = HoldLimits::new(0.8, &squeeze, 0.04);
        assert!((l.tangential_n - 160.0).abs() < 1e-9);
        assert!((l.torsion_nm - 0.8 * (0.5 + 1.0)).abs() < 1e-9);
        assert!((l.couple_nm - 0.8 * 100.0 * 0.04).abs() < 1e-9);
        // One pad pressing alone makes no couple.
        let one = PadSqueeze {
            normal_n: [100.0, 0.0],
            ..squeeze
        };
        assert_eq!(HoldLimits::new(0.8, &one, 0.04).couple_nm, 0.0);
    }

    #[test]
    fn patch_radius_of_a_square_and_a_point() {
        // The corners of a 20 mm square in the y-z plane, seen along x: 14.1 mm from the centre.
        let corners: Vec<Point3<f64>> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .iter()
            .map(|&(y, z)| Point3::new(0.3, 0.01 * y, 0.01 * z))
            .collect();
        let r = patch_radius_m(&corners, &Vector3::x());
        assert!(
            (r - MEAN_LEVER_FRACTION * 0.01 * 2f64.sqrt()).abs() < 1e-12,
            "{r}"
        );
        // A single point still has the rubber's few millimetres.
        assert_eq!(
            patch_radius_m(&[Point3::origin()], &Vector3::x()),
            MIN_PATCH_RADIUS_M
        );
    }
}
