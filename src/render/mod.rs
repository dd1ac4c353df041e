//! The only module that names wgpu: the device, the scene shader, and rendering of snapshots.

mod cache;
pub mod gpu;
pub mod projection;
pub mod renderer;
pub mod shaders;

pub use gpu::{Gpu, RenderError};
pub use renderer::{RenderOutput, Renderer};
