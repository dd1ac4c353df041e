//! A small golden image of a seeded scene matches the committed one within a stated tolerance, drawn
//! by the CPU rasteriser and by the wgpu renderer (that one skipped, with a notice, without an adapter).
//!
//! Tolerance: mean absolute difference at most 1.5 levels per channel, and at most 1% of pixels
//! differ by more than 32 levels in any channel (rasterisation edges may move between Mesa versions).
//! Regenerate with `PICKMAP_BLESS=1 cargo test --release --test render render_golden_image` after a deliberate change.

use crate::common;

use pickmap::geometry::camera::Camera;
use pickmap::render::Renderer;
use pickmap::scene::ObjectSet;
use pickmap::scene::setup::StaticScene;

const GOLDEN: &str = "tests/golden/seed7_five_objects_rgb.png";

#[test]
fn cpu_render_matches_golden_rgb() {
    matches_golden(Renderer::cpu());
}

#[test]
fn gpu_render_matches_golden_rgb() {
    if let Some(gpu) = common::gpu_or_skip("gpu_render_matches_golden_rgb") {
        matches_golden(Renderer::new(gpu));
    }
}

fn matches_golden(mut renderer: Renderer) {
    let set = ObjectSet::open(&common::assets().join("objects")).unwrap();
    let names: Vec<String> = [
        "YcbHammer",
        "YcbMediumClamp",
        "YcbMustardBottle",
        "YcbPowerDrill",
        "YcbTomatoSoupCan",
    ]
    .map(String::from)
    .to_vec();
    let scene = StaticScene::build(&common::assets(), &set, &names, 7).unwrap();
    let obs = renderer
        .observe(&scene.camera_snapshot(), &Camera::homework_top_down())
        .unwrap();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(GOLDEN);
    if std::env::var_os("PICKMAP_BLESS").is_some() && renderer.gpu().is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        obs.rgb_image().save(&path).unwrap();
    }
    let golden = image::open(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgb8();
    assert_eq!(golden.dimensions(), (128, 128));
    let (mut sum, mut big) = (0.0f64, 0usize);
    for (a, b) in golden.pixels().zip(obs.rgb_image().pixels()) {
        let d: Vec<i32> = (0..3).map(|c| (a[c] as i32 - b[c] as i32).abs()).collect();
        sum += d.iter().sum::<i32>() as f64;
        big += d.iter().any(|&v| v > 32) as usize;
    }
    let mean = sum / (128.0 * 128.0 * 3.0);
    assert!(mean <= 1.5, "mean absolute difference {mean:.3} levels");
    assert!(
        big as f64 <= 0.01 * 128.0 * 128.0,
        "{big} pixels differ by more than 32 levels"
    );
    // The scene is not trivially empty: every object shows in the mask.
    for id in 1..=5 {
        assert!(obs.mask.contains(&id), "object {id} missing from the mask");
    }
}
