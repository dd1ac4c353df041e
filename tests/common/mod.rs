//! Helpers shared by the integration tests.
#![allow(dead_code)]

pub mod fixture;
#[cfg(feature = "gui")]
pub mod gui;
pub mod sim;

use std::path::PathBuf;
use std::sync::Arc;

use nalgebra::Isometry3;
use pickmap::render::{Gpu, RenderDevice, Renderer};
use pickmap::scene::mesh::TriMesh;
use pickmap::scene::{DrawItem, Material, Workcell};

pub fn assets() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets")
}

pub fn workcell() -> Workcell {
    Workcell::load(&assets()).expect("shipped assets load")
}

/// The renderer the program would pick here: `$PICKMAP_RENDERER`, else a GPU adapter when there is
/// one (lavapipe counts), else the CPU rasteriser.
pub fn renderer() -> Renderer {
    Renderer::new(render_device())
}

/// The render device the program would pick here (see [`renderer`]).
pub fn render_device() -> RenderDevice {
    RenderDevice::from_env().expect("PICKMAP_RENDERER is auto, gpu or cpu")
}

/// Says that `test` of this test binary is skipped, and why, on the process's stderr: the harness
/// captures `eprintln!` of passing tests, not writes to the stream itself, so the line always shows
/// (`.ci/run` counts these lines and reruns their binaries where a GPU adapter exists). With
/// `PICKMAP_NO_SKIP` set (that rerun), a skip is a failure instead.
pub fn skip(test: &str, reason: &str) {
    use std::io::Write;
    if std::env::var_os("PICKMAP_NO_SKIP").is_some() {
        panic!("{test} cannot run here and PICKMAP_NO_SKIP is set: {reason}");
    }
    let line = format!("SKIPPED [{}] {test}: {reason}\n", env!("CARGO_CRATE_NAME"));
    let _ = std::io::stderr().write_all(line.as_bytes());
}

/// The machine's GPU adapter, or `None` after a skip notice for `test`.
pub fn gpu_or_skip(test: &str) -> Option<Gpu> {
    match Gpu::headless() {
        Ok(gpu) => Some(gpu),
        Err(pickmap::render::RenderError::NoAdapter { reason }) => {
            skip(test, &format!("no GPU adapter ({reason})"));
            None
        }
        Err(e) => {
            skip(test, &e.to_string());
            None
        }
    }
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

/// Runs the built `pickmap` from the repository root with `args`: whether it succeeded, its
/// stdout and its stderr.
pub fn run_pickmap<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> (bool, String, String) {
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_pickmap"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .expect("pickmap starts");
    (
        output.status.success(),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}
