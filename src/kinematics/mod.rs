//! Pure kinematics (nalgebra): forward kinematics of URDF joint trees and the UR5's DH model.

pub mod chain;
pub mod trajectory;
pub mod ur5;
