//! Rendering: depth and masks against the camera facts, golden images, the CPU renderer against wgpu.
//!
//! One test binary per tier (each links wgpu, candle and eframe once); one behaviour per file.

#[path = "../common/mod.rs"]
mod common;

mod render_cpu_and_gpu_pick_the_same_grasps;
mod render_cpu_matches_gpu;
mod render_cube_mask_and_depth;
mod render_each_object_visible;
mod render_empty_tote_depth;
mod render_golden_image;
mod shaders_validate_with_naga;
