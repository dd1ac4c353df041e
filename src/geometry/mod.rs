//! Pure geometry of the camera and its images: the pinhole model, image and world grasps, observations.

pub mod camera;
pub mod grasp;
pub mod observation;
