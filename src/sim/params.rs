//! The physics recipe (docs/ARCHITECTURE.md) as named constants: several rapier defaults silently
//! break grasping.

/// Physics step (s).
pub const DT_S: f64 = 1.0 / 240.0;
/// Solver iterations per step (8 jitters less than 4).
pub const SOLVER_ITERATIONS: usize = 8;
/// Contact softness natural frequency (Hz); rapier's default 30 lets light fingers punch through.
pub const CONTACT_NATURAL_FREQUENCY_HZ: f32 = 100.0;
/// Pad friction where the gripper URDF gives none (combined with Max); object friction comes from each URDF (0.8 for ours).
pub const PAD_FRICTION: f64 = 1.0;
/// Finger mass (kg).
pub const FINGER_MASS_KG: f64 = 0.2;
/// Closing speed of the finger motor (m/s).
pub const FINGER_SPEED_M_S: f32 = 0.1;
/// Grip-force limit of each finger's motor (N).
pub const GRIP_FORCE_N: f32 = 100.0;
/// Joint speed and acceleration limits of arm moves (rad/s, rad/s^2).
pub const JOINT_SPEED_RAD_S: f64 = 3.0;
pub const JOINT_ACCELERATION_RAD_S2: f64 = 10.0;
/// Straight-line tool moves (descend, lift): speed (m/s) and acceleration (m/s^2).
pub const LINEAR_SPEED_M_S: f64 = 1.0;
pub const LINEAR_ACCELERATION_M_S2: f64 = 4.0;
/// The descent stops where the hand presses objects down harder than this (N), as the UR5's force
/// limit stops the arm: a kinematic arm would otherwise drive an object into the floor.
pub const DESCENT_FORCE_LIMIT_N: f64 = 150.0;
/// An object is at rest below these speeds (m/s, rad/s).
pub const REST_LINEAR_M_S: f64 = 0.01;
pub const REST_ANGULAR_RAD_S: f64 = 0.1;
/// How many times spawning drops again an object that bounced out of tote 1.
pub const MAX_SPAWN_REDROPS: usize = 3;
/// Longest settling of one dropped object, and of the whole pile, before a warning (s).
pub const SETTLE_ONE_MAX_S: f64 = 3.0;
pub const SETTLE_ALL_MAX_S: f64 = 5.0;
/// Linkage between the fingers' travels (N/m, N s/m): explicit forces, so the stiffness stays well
/// inside what a 0.2 kg finger at 1/240 s integrates stably.
pub const LINKAGE_STIFFNESS_N_M: f64 = 5_000.0;
pub const LINKAGE_DAMPING_N_S_M: f64 = 40.0;
/// Finger position servo (N/m, N s/m); with the force limit it closes at a bounded speed and grips at GRIP_FORCE_N.
pub const FINGER_SERVO_STIFFNESS: f32 = 50_000.0;
pub const FINGER_SERVO_DAMPING: f32 = 100.0;
/// Joint speed and acceleration while carrying an object to tote 2 (rad/s, rad/s^2).
pub const CARRY_SPEED_RAD_S: f64 = 1.5;
pub const CARRY_ACCELERATION_RAD_S2: f64 = 1.5;
/// Angular damping of objects (1/s), standing in for rolling resistance.
pub const OBJECT_ANGULAR_DAMPING: f32 = 2.0;
