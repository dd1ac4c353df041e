//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod fixture;
pub mod gui;
pub mod sim;

use std::path::PathBuf;
use std::sync::Arc;

use nalgebra::Isometry3;
use pickmap::render::{Gpu, Renderer};
use pickmap::scene::mesh::TriMesh;
use pickmap::scene::{DrawItem, Material, Workcell};

pub fn assets() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets")
}

pub fn workcell() -> Workcell {
    Workcell::load(&assets()).expect("shipped assets load")
}

/// A renderer on the machine's adapter; in CI that is Mesa's lavapipe. Fails (never skips) without one.
pub fn renderer() -> Renderer {
    Renderer::new(
        Gpu::headless().expect("a Vulkan adapter (install mesa-vulkan-drivers libvulkan1)"),
    )
}

/// A box draw item at `pose` with a flat colour.
pub fn box_item(size: [f32; 3], pose: Isometry3<f64>, rgba: [f32; 4], mask_id: u32) -> DrawItem {
    let mesh: Arc<TriMesh> = TriMesh::cuboid(size);
    DrawItem {
        mesh,
        world_from_mesh: pose,
        material: Material::color(rgba),
        mask_id,
    }
}

/// A fresh, empty temporary folder.
pub fn temp_dir(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("pickmap-{name}-"))
        .tempdir()
        .expect("temp dir")
}
