//! Rendering of scene snapshots: wgpu (the only module that names it) or a CPU rasteriser that
//! follows the same camera model and shading.

mod batch;
mod cache;
pub mod cpu_renderer;
pub mod device;
pub mod gpu;
mod gpu_renderer;
pub mod projection;
mod raster;
pub mod renderer;
pub mod scene_images;
pub mod shaders;
pub mod shading;

pub use device::{RenderDevice, RendererChoice};
pub use gpu::{Gpu, RenderError};
pub use renderer::{RenderOutput, Renderer};
