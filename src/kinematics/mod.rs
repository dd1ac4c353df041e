//! Pure kinematics (nalgebra): the UR5's DH model and inverse kinematics, and joint-space trajectories.

pub mod trajectory;
pub mod ur5;
