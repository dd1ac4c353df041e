//! Grasp and place sequences as step-able tasks (the GUI steps them frame by frame; headless runs them out).

use std::collections::VecDeque;

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::Serialize;

pub use super::outcome::{FailureReason, GraspOutcome, Held, PlaceOutcome};
use super::params::PhysicsParams;
use super::{GripperCommand, Sim};
use crate::geometry::grasp::WorldGrasp;
use crate::kinematics::trajectory::{JointMove, Trapezoid};
use crate::kinematics::ur5::{self, Unreachable};
use crate::scene::workcell::Tote;

/// Height of the approach and lift above the grasp (m), as in the homework.
pub const APPROACH_HEIGHT_M: f64 = 0.3;

/// A held object must be this high at home to count (m).
pub const HELD_HEIGHT_M: f64 = 0.3;
/// Fully closed below this opening (m).
pub const CLOSED_OPENING_M: f64 = 0.002;
/// Tilts of an open hand that still carries something after the release (one each way).
const MAX_SHAKES: u32 = 2;
/// The wait after a tilt before the hand looks again (s): what slid off has left the hand by then.
const SHAKE_SETTLE_S: f64 = 0.25;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    Open,
    MoveAbove,
    Descend,
    Close,
    Lift,
    GoHome,
    MoveToPlace,
    Release,
    /// Tilting off an object that stayed on the open hand after the release.
    ShakeOff,
    Return,
}

enum Segment {
    Gripper {
        command: GripperCommand,
        min_s: f64,
        max_s: f64,
    },
    Joints(JointMove<6>),
    /// Straight tool-tip line between two flange poses (world frame).
    Line {
        from: Isometry3<f64>,
        to: Isometry3<f64>,
        profile: Trapezoid,
    },
    Hold {
        s: f64,
    },
}

impl Segment {
    fn line(from: Isometry3<f64>, to: Isometry3<f64>, physics: &PhysicsParams) -> Self {
        let d = (to.translation.vector - from.translation.vector).norm();
        Segment::Line {
            from,
            to,
            profile: Trapezoid::new(
                d,
                physics.linear_speed_m_s,
                physics.linear_acceleration_m_s2,
            ),
        }
    }
}

/// What one step of a task reports.
#[derive(Debug, Clone, PartialEq)]
pub enum TaskStatus<T> {
    Running(Phase),
    Finished(T),
}

enum Kind {
    Grasp,
    Place,
}

/// A running grasp or place sequence.
pub struct Task {
    kind: Kind,
    segments: VecDeque<(Phase, Segment)>,
    elapsed_s: f64,
    calm_s: f64,
    last_opening_m: Option<f64>,
    start_time_s: f64,
    touched_on_descent: bool,
    held_after_close: Option<usize>,
    held_at_start: Option<usize>,
    /// What was still between the pads once the jaw had opened fully (a wedged object).
    held_after_open: Option<usize>,
    unreachable: Option<Unreachable>,
    /// Tilts done to shake off what stayed on the open hand.
    shakes: u32,
}

/// World pose of the flange that puts the tool tip at `tip` with the fingers closing along `yaw_rad`.
pub fn flange_for_tool_tip(
    tip: &nalgebra::Point3<f64>,
    yaw_rad: f64,
    tool_tip_m: f64,
) -> Isometry3<f64> {
    let x = Vector3::new(yaw_rad.cos(), yaw_rad.sin(), 0.0);
    let z = Vector3::new(0.0, 0.0, -1.0);
    let y = z.cross(&x);
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
        Matrix3::from_columns(&[x, y, z]),
    ));
    Isometry3::from_parts(
        Translation3::new(tip.x, tip.y, tip.z + tool_tip_m),
        rotation,
    )
}

/// `world_from_flange` turned by `angle_rad` about the fingers' closing axis (the flange's x) through
/// the tool tip, `tool_tip_m` below the flange: the pads swing sideways, the tip ends where it was.
fn tilted_about_tool_tip(
    world_from_flange: &Isometry3<f64>,
    angle_rad: f64,
    tool_tip_m: f64,
) -> Isometry3<f64> {
    let axis = world_from_flange.rotation * Vector3::x_axis();
    let tip = world_from_flange * nalgebra::Point3::new(0.0, 0.0, tool_tip_m);
    let turn = UnitQuaternion::from_axis_angle(&axis, angle_rad);
    Isometry3::rotation_wrt_point(turn, tip) * world_from_flange
}

/// The lift's move toward the middle of tote 1 from above `tip` (world, floor plane): at most
/// `max_m`, never past the middle; none for a grasp outside tote 1.
fn inward_shift(tip: &nalgebra::Point3<f64>, max_m: f64) -> Vector3<f64> {
    if max_m <= 0.0 || !Tote::One.is_over(tip) {
        return Vector3::zeros();
    }
    let c = Tote::One.centre();
    let to_middle = Vector3::new(c.x - tip.x, c.y - tip.y, 0.0);
    let d = to_middle.norm();
    if d < 1e-9 {
        Vector3::zeros()
    } else {
        to_middle * (max_m.min(d) / d)
    }
}

fn solve(world_from_flange: &Isometry3<f64>, seed: &[f64; 6]) -> Result<[f64; 6], Unreachable> {
    ur5::inverse_kinematics(
        &(ur5::world_from_base().inverse() * world_from_flange),
        seed,
    )
}

impl Task {
    /// Plans the homework grasp: open, above (+0.3 m), descend, close, lift (+0.3 m; after its first
    /// [`PhysicsParams::lift_straight_m`] also toward tote 1's middle), home. Errors when
    /// the approach or grasp pose has no joint solution.
    pub fn grasp(sim: &Sim, grasp: &WorldGrasp) -> Result<Self, Unreachable> {
        let physics = sim.physics();
        let mut tip = grasp.position_m;
        // Never so low that the pads touch the tote floor (the oracle plans with the same rule).
        tip.z = sim.workcell().gripper_geometry.tool_tip_z(tip.z);
        // The jaw is symmetric: turn the wrist the shorter way.
        let current = ur5::world_from_flange(&sim.arm_joints());
        let current_x = current.rotation * Vector3::x();
        let current_yaw = current_x.y.atan2(current_x.x);
        let mut yaw = grasp.yaw_rad;
        let wrap = |a: f64| {
            (a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
        };
        if wrap(yaw - current_yaw).abs() > std::f64::consts::FRAC_PI_2 {
            yaw += std::f64::consts::PI;
        }
        let at_grasp = flange_for_tool_tip(&tip, yaw, sim.tool_tip_m());
        let above = Isometry3::from_parts(
            Translation3::from(
                at_grasp.translation.vector + Vector3::new(0.0, 0.0, APPROACH_HEIGHT_M),
            ),
            at_grasp.rotation,
        );
        let q_above = solve(&above, &sim.arm_joints())?;
        // The descent is a straight tool line solved step by step; check it at 1 cm intervals now,
        // so a grasp whose line crosses a place the arm cannot reach (near the base) fails before
        // the arm moves.
        let steps = (APPROACH_HEIGHT_M / 0.01).ceil() as usize;
        let mut q = q_above;
        for k in 1..=steps {
            let s = k as f64 / steps as f64;
            let on_line = Isometry3::from_parts(
                Translation3::from(
                    above
                        .translation
                        .vector
                        .lerp(&at_grasp.translation.vector, s),
                ),
                at_grasp.rotation,
            );
            q = solve(&on_line, &q)?;
        }
        let mut segments = VecDeque::new();
        segments.push_back((
            Phase::Open,
            Segment::Gripper {
                command: GripperCommand::Open,
                min_s: 0.05,
                max_s: 0.6,
            },
        ));
        segments.push_back((
            Phase::MoveAbove,
            Segment::Joints(JointMove::new(
                sim.arm_joints(),
                q_above,
                physics.joint_speed_rad_s,
                physics.joint_acceleration_rad_s2,
            )),
        ));
        segments.push_back((Phase::Descend, Segment::line(above, at_grasp, physics)));
        segments.push_back((
            Phase::Close,
            Segment::Gripper {
                command: GripperCommand::Close,
                min_s: 0.1,
                max_s: 1.2,
            },
        ));
        let inward = inward_shift(&tip, physics.lift_inward_m);
        let straight_m = physics.lift_straight_m.clamp(0.0, APPROACH_HEIGHT_M);
        if inward.norm() > 0.0 && straight_m < APPROACH_HEIGHT_M {
            let lift_top = Isometry3::from_parts(
                Translation3::from(above.translation.vector + inward),
                above.rotation,
            );
            let risen = Isometry3::from_parts(
                Translation3::from(at_grasp.translation.vector + Vector3::z() * straight_m),
                at_grasp.rotation,
            );
            segments.push_back((Phase::Lift, Segment::line(at_grasp, risen, physics)));
            segments.push_back((Phase::Lift, Segment::line(risen, lift_top, physics)));
        } else {
            segments.push_back((Phase::Lift, Segment::line(at_grasp, above, physics)));
        }
        // The return home is planned when the lift ends (its start is wherever the arm is then).
        Ok(Self::new(Kind::Grasp, segments, sim))
    }

    /// Plans the homework place: above tote 2, open, home.
    pub fn place(sim: &Sim) -> Self {
        let physics = sim.physics();
        let mut segments = VecDeque::new();
        // Carrying: gentler than empty moves, so long objects held off-centre do not swing out.
        segments.push_back((
            Phase::MoveToPlace,
            Segment::Joints(JointMove::new(
                sim.arm_joints(),
                ur5::PLACE_JOINTS_RAD,
                physics.carry_speed_rad_s,
                physics.carry_acceleration_rad_s2,
            )),
        ));
        segments.push_back((
            Phase::Release,
            Segment::Gripper {
                command: GripperCommand::Open,
                min_s: 0.1,
                max_s: 0.6,
            },
        ));
        segments.push_back((Phase::Release, Segment::Hold { s: 0.5 }));
        segments.push_back((
            Phase::Return,
            Segment::Joints(JointMove::new(
                ur5::PLACE_JOINTS_RAD,
                ur5::HOME_JOINTS_RAD,
                physics.joint_speed_rad_s,
                physics.joint_acceleration_rad_s2,
            )),
        ));
        let mut task = Self::new(Kind::Place, segments, sim);
        task.held_at_start = sim.object_between_pads();
        task
    }

    fn new(kind: Kind, segments: VecDeque<(Phase, Segment)>, sim: &Sim) -> Self {
        Self {
            kind,
            segments,
            elapsed_s: 0.0,
            calm_s: 0.0,
            last_opening_m: None,
            start_time_s: sim.time_s(),
            touched_on_descent: false,
            held_after_close: None,
            held_at_start: None,
            held_after_open: None,
            unreachable: None,
            shakes: 0,
        }
    }

    /// Advances the task by one physics step.
    pub fn step(&mut self, sim: &mut Sim) -> TaskStatus<TaskResult> {
        let Some((phase, segment)) = self.segments.front() else {
            return TaskStatus::Finished(self.finish(sim));
        };
        let phase = *phase;
        let dt_s = sim.physics().dt_s;
        let t = self.elapsed_s + dt_s;
        let done = match segment {
            Segment::Gripper {
                command,
                min_s,
                max_s,
            } => {
                sim.set_gripper(*command);
                sim.drive_arm(sim.arm_joints());
                // Stalled when the opening stops changing (the fingers may still shove the object sideways).
                let opening = sim.gripper_opening_m();
                let still = self
                    .last_opening_m
                    .is_some_and(|o| ((opening - o) / dt_s).abs() < 0.005);
                self.last_opening_m = Some(opening);
                self.calm_s = if still { self.calm_s + dt_s } else { 0.0 };
                t >= *max_s || (t >= *min_s && self.calm_s >= 0.05)
            }
            Segment::Joints(m) => {
                sim.drive_arm(m.sample(t));
                t >= m.duration_s()
            }
            Segment::Line { from, to, profile } => {
                let s = profile.fraction(t);
                let target = Isometry3::from_parts(
                    Translation3::from(from.translation.vector.lerp(&to.translation.vector, s)),
                    from.rotation.slerp(&to.rotation, s),
                );
                match solve(&target, &sim.arm_joints()) {
                    Ok(q) => sim.drive_arm(q),
                    Err(e) => {
                        self.unreachable = Some(e);
                        self.segments.clear();
                        return TaskStatus::Finished(self.finish(sim));
                    }
                }
                t >= profile.duration_s()
            }
            Segment::Hold { s } => {
                sim.drive_arm(sim.arm_joints());
                t >= *s
            }
        };
        sim.step();
        if phase == Phase::Descend
            && !done
            && sim.vertical_push_on_objects_n() > sim.physics().descent_force_limit_n
        {
            self.stop_descent_here(sim, t);
            return TaskStatus::Running(phase);
        }
        if phase == Phase::Descend && !self.touched_on_descent && sim.arm_touches_object() {
            self.touched_on_descent = true;
            tracing::debug!(
                t_s = t,
                "first touch on the descent:\n{}",
                sim.arm_contact_report()
            );
        }
        if tracing::enabled!(tracing::Level::DEBUG) {
            self.log_objects_leaving(sim, phase, t);
        }
        self.elapsed_s = t;
        if done {
            tracing::debug!(
                ?phase,
                t_s = t,
                opening_m = sim.gripper_opening_m(),
                flange = ?ur5::world_from_flange(&sim.arm_joints()).translation.vector.as_slice(),
                held = ?sim.object_between_pads(),
                objects = ?sim.objects().iter().map(|o| sim.object_position(o).coords.as_slice().to_vec()).collect::<Vec<_>>(),
                "phase done"
            );
            tracing::trace!("contacts:\n{}", sim.finger_contact_report());
            self.elapsed_s = 0.0;
            self.calm_s = 0.0;
            self.last_opening_m = None;
            self.segments.pop_front();
            match phase {
                Phase::Open => self.held_after_open = sim.object_between_pads(),
                Phase::Close => self.held_after_close = sim.object_between_pads(),
                Phase::Lift if !matches!(self.segments.front(), Some((Phase::Lift, _))) => {
                    // Something between the pads goes home at the carry's speed: the empty
                    // swing's 3 rad/s shook loose and threw objects the lift had held.
                    let physics = sim.physics();
                    let (speed, acceleration) = match sim.object_between_pads() {
                        Some(_) => (physics.carry_speed_rad_s, physics.carry_acceleration_rad_s2),
                        None => (physics.joint_speed_rad_s, physics.joint_acceleration_rad_s2),
                    };
                    let home =
                        JointMove::new(sim.arm_joints(), ur5::HOME_JOINTS_RAD, speed, acceleration);
                    self.segments
                        .push_back((Phase::GoHome, Segment::Joints(home)));
                }
                Phase::Release | Phase::ShakeOff
                    if matches!(self.segments.front(), Some((Phase::Return, _))) =>
                {
                    self.shake_off_what_stays(sim);
                }
                _ => {}
            }
        }
        if self.segments.is_empty() {
            TaskStatus::Finished(self.finish(sim))
        } else {
            TaskStatus::Running(phase)
        }
    }

    /// Ends the descent where the hand now is (it pressed an object down harder than the arm's force
    /// limit) and starts the lift from here, as a UR5's protective stop would before the object is
    /// driven into the floor.
    fn stop_descent_here(&mut self, sim: &Sim, t_s: f64) {
        let here = ur5::world_from_flange(&sim.arm_joints());
        tracing::debug!(
            t_s,
            push_n = sim.vertical_push_on_objects_n(),
            flange_z_m = here.translation.z,
            "the descent pressed an object down: stopping it here\n{}",
            sim.vertical_push_report()
        );
        self.touched_on_descent |= sim.arm_touches_object();
        self.segments.pop_front();
        self.elapsed_s = 0.0;
        // The lift starts here. One in two parts whose straight part ends below here (the hand
        // stopped higher up than that) starts with its second part: it never goes down again.
        let Some(first) = self.segments.iter().position(|(p, _)| *p == Phase::Lift) else {
            return;
        };
        let ends_below = |segment: &Segment| match segment {
            Segment::Line { to, .. } => to.translation.z <= here.translation.z,
            _ => false,
        };
        let second_part = matches!(self.segments.get(first + 1), Some((Phase::Lift, _)));
        if second_part && ends_below(&self.segments[first].1) {
            self.segments.remove(first);
        }
        if let Segment::Line { to, .. } = self.segments[first].1 {
            self.segments[first].1 = Segment::line(here, to, sim.physics());
        }
    }

    /// Before the swing home from tote 2: if the open hand still carries something (an object hung
    /// on a finger, riding on another or wedged between the pads: the swing home threw those out of
    /// the totes), tilts it off, once each way, at the carry's joint speed, and waits for what fell;
    /// what still stays goes home at the carry's speed instead of being thrown.
    fn shake_off_what_stays(&mut self, sim: &Sim) {
        let physics = sim.physics();
        let load_n = sim.vertical_push_on_objects_n();
        // An object wedged between the open pads can hang on their friction alone, which presses
        // no load down on the hand.
        let wedged = sim.object_between_pads();
        if load_n <= physics.place_empty_load_n && wedged.is_none() {
            return;
        }
        tracing::debug!(
            load_n,
            ?wedged,
            shakes = self.shakes,
            "the open hand still carries something"
        );
        let joints = sim.arm_joints();
        let (speed, acceleration) = (physics.carry_speed_rad_s, physics.carry_acceleration_rad_s2);
        let sign = if self.shakes.is_multiple_of(2) {
            1.0
        } else {
            -1.0
        };
        // The tilted pose is solved only while tilts are left.
        let tilted_joints = (self.shakes < MAX_SHAKES && physics.shake_tilt_rad > 0.0)
            .then(|| {
                let here = ur5::world_from_flange(&joints);
                let angle_rad = sign * physics.shake_tilt_rad;
                solve(
                    &tilted_about_tool_tip(&here, angle_rad, sim.tool_tip_m()),
                    &joints,
                )
                .ok()
            })
            .flatten();
        match tilted_joints {
            Some(tilted_joints) => {
                // Pushed to the front in reverse: tilt, back, wait, then look again.
                let legs = [
                    Segment::Joints(JointMove::new(joints, tilted_joints, speed, acceleration)),
                    Segment::Joints(JointMove::new(tilted_joints, joints, speed, acceleration)),
                    Segment::Hold { s: SHAKE_SETTLE_S },
                ];
                for leg in legs.into_iter().rev() {
                    self.segments.push_front((Phase::ShakeOff, leg));
                }
                self.shakes += 1;
            }
            _ => {
                if let Some((Phase::Return, Segment::Joints(_))) = self.segments.front() {
                    self.segments[0].1 = Segment::Joints(JointMove::new(
                        joints,
                        ur5::HOME_JOINTS_RAD,
                        speed,
                        acceleration,
                    ));
                }
            }
        }
    }

    /// Logs the step, phase and speed at which an object leaves (or re-enters) both totes (sideways
    /// or through the floor), to tell knocks on the descent from drops in the lift or the swing.
    fn log_objects_leaving(&self, sim: &mut Sim, phase: Phase, t_s: f64) {
        for (i, outside) in sim.objects_crossing_tote_bounds() {
            let o = &sim.objects()[i];
            let p = sim.object_position(o);
            tracing::debug!(
                object = %o.name,
                ?phase,
                t_s,
                position = ?p.coords.as_slice(),
                speed_m_s = sim.object_speed_m_s(o),
                between_pads = sim.object_between_pads() == Some(i),
                "{} the totes",
                if outside { "left" } else { "came back into" }
            );
            tracing::trace!(
                "what touches the gripper and the arm then:\n{}{}",
                sim.finger_contact_report(),
                sim.arm_contact_report()
            );
        }
    }

    fn finish(&mut self, sim: &Sim) -> TaskResult {
        let sim_time_s = sim.time_s() - self.start_time_s;
        match self.kind {
            Kind::Grasp => {
                let opening_m = sim.gripper_opening_m();
                let held = sim
                    .object_between_pads()
                    .filter(|&i| sim.object_position(&sim.objects()[i]).z > HELD_HEIGHT_M);
                let stuck = held.is_some() && held == self.held_after_open;
                let result = match held {
                    _ if self.unreachable.is_some() => Err(FailureReason::Unreachable),
                    Some(i) if opening_m > CLOSED_OPENING_M && !stuck => Ok(Held {
                        object: sim.objects()[i].name.clone(),
                    }),
                    _ if stuck => Err(FailureReason::StuckInGripper),
                    _ if self.touched_on_descent => Err(FailureReason::Collision),
                    _ if self.held_after_close.is_some() => Err(FailureReason::Slipped),
                    _ => Err(FailureReason::Missed),
                };
                TaskResult::Grasp(GraspOutcome {
                    result,
                    opening_m,
                    sim_time_s,
                })
            }
            Kind::Place => {
                let object = self.held_at_start.map(|i| sim.objects()[i].name.clone());
                let in_tote_2 = self
                    .held_at_start
                    .is_some_and(|i| Tote::Two.contains(&sim.object_position(&sim.objects()[i])));
                TaskResult::Place(PlaceOutcome {
                    object,
                    in_tote_2,
                    sim_time_s,
                })
            }
        }
    }

    /// Runs the task to its end.
    pub fn run(self, sim: &mut Sim) -> TaskResult {
        self.run_observed(sim, &mut |_: &Sim| {})
    }

    /// Runs the task to its end, calling `observer` after every physics step (the GUI streams scenes
    /// from it; headless callers pass a no-op).
    pub fn run_observed(mut self, sim: &mut Sim, observer: &mut dyn FnMut(&Sim)) -> TaskResult {
        // Bounded: no sequence here takes a minute of simulated time.
        for _ in 0..(60.0 / sim.physics().dt_s) as usize {
            let status = self.step(sim);
            observer(sim);
            if let TaskStatus::Finished(r) = status {
                return r;
            }
        }
        self.finish(sim)
    }
}

/// The end of a task.
#[derive(Debug, Clone, PartialEq)]
pub enum TaskResult {
    Grasp(GraspOutcome),
    Place(PlaceOutcome),
}

impl Sim {
    /// Runs the homework grasp sequence headless. Unreachable poses are an outcome, not an error.
    pub fn execute_grasp(&mut self, grasp: &WorldGrasp) -> GraspOutcome {
        self.execute_grasp_observed(grasp, &mut |_: &Sim| {})
    }

    /// [`Sim::execute_grasp`], calling `observer` after every physics step.
    pub fn execute_grasp_observed(
        &mut self,
        grasp: &WorldGrasp,
        observer: &mut dyn FnMut(&Sim),
    ) -> GraspOutcome {
        match Task::grasp(self, grasp) {
            Ok(task) => self.execute_planned_grasp_observed(task, observer),
            Err(e) => {
                tracing::debug!("{e}");
                GraspOutcome {
                    result: Err(FailureReason::Unreachable),
                    opening_m: self.gripper_opening_m(),
                    sim_time_s: 0.0,
                }
            }
        }
    }

    /// Runs a grasp `task` planned with [`Task::grasp`] on this sim as it stands (a policy that
    /// checked the grasp is reachable hands its plan on, so the grasp is planned once).
    pub fn execute_planned_grasp_observed(
        &mut self,
        task: Task,
        observer: &mut dyn FnMut(&Sim),
    ) -> GraspOutcome {
        match task.run_observed(self, observer) {
            TaskResult::Grasp(g) => g,
            TaskResult::Place(_) => unreachable!("a grasp task ends with a grasp outcome"),
        }
    }

    /// Runs the homework place sequence headless.
    pub fn execute_place(&mut self) -> PlaceOutcome {
        self.execute_place_observed(&mut |_: &Sim| {})
    }

    /// [`Sim::execute_place`], calling `observer` after every physics step.
    pub fn execute_place_observed(&mut self, observer: &mut dyn FnMut(&Sim)) -> PlaceOutcome {
        match Task::place(self).run_observed(self, observer) {
            TaskResult::Place(p) => p,
            TaskResult::Grasp(_) => unreachable!("a place task ends with a place outcome"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point3;

    #[test]
    fn the_shake_turns_the_hand_about_its_closing_axis_through_the_tool_tip() {
        // Fingers closing along world y, the tip 0.15 m below a flange at (-0.5, 0, 0.83).
        let tip = Point3::new(-0.5, 0.0, 0.68);
        let flange = flange_for_tool_tip(&tip, std::f64::consts::FRAC_PI_2, 0.15);
        let tilted = tilted_about_tool_tip(&flange, 0.5, 0.15);
        let tilted_tip = tilted * Point3::new(0.0, 0.0, 0.15);
        assert!((tilted_tip - tip).norm() < 1e-12, "{tilted_tip}");
        // The closing axis stays; the approach axis (flange z, down) leans 0.5 rad off the vertical.
        let closing = tilted.rotation * Vector3::x();
        assert!((closing - Vector3::y()).norm() < 1e-12, "{closing}");
        let approach = tilted.rotation * Vector3::z();
        assert!((approach.dot(&-Vector3::z()) - 0.5f64.cos()).abs() < 1e-12);
        // The flange swings 0.15 sin(0.5) m sideways, across the closing axis.
        let d = tilted.translation.vector - flange.translation.vector;
        assert!(
            (d.x.abs() - 0.15 * 0.5f64.sin()).abs() < 1e-12 && d.y.abs() < 1e-12,
            "{d}"
        );
    }

    #[test]
    fn the_lift_moves_toward_the_middle_of_tote_1_and_never_past_it() {
        // Tote 1's middle is (0.5, 0): from (0.5, 0.3) the move is 0.1 m toward -y.
        let s = inward_shift(&Point3::new(0.5, 0.3, 0.05), 0.1);
        assert!((s - Vector3::new(0.0, -0.1, 0.0)).norm() < 1e-12, "{s}");
        // From (0.3, -0.15), 0.25 m off the middle along (0.8, 0.6): 0.1 m along it.
        let s = inward_shift(&Point3::new(0.3, -0.15, 0.05), 0.1);
        assert!((s - Vector3::new(0.08, 0.06, 0.0)).norm() < 1e-12, "{s}");
        // 3 cm from the middle: only the 3 cm, not past it.
        let s = inward_shift(&Point3::new(0.53, 0.0, 0.05), 0.1);
        assert!((s - Vector3::new(-0.03, 0.0, 0.0)).norm() < 1e-12, "{s}");
        // Over tote 2, or turned off: straight up.
        assert_eq!(
            inward_shift(&Point3::new(-0.5, 0.3, 0.05), 0.1),
            Vector3::zeros()
        );
        assert_eq!(
            inward_shift(&Point3::new(0.5, 0.3, 0.05), 0.0),
            Vector3::zeros()
        );
    }
}
