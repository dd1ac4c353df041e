//! The CPU rasteriser draws what the wgpu renderer draws, on the same scenes: seeded bins of all
//! fifteen objects and of the five training objects, a textured box, a free view of the workcell
//! and a view whose near plane cuts the geometry.
//!
//! Tolerance, per image: colour within the golden-image test's (mean absolute difference at most
//! 1.5 levels per channel, at most 1 % of pixels off by more than 32 levels); the mask equal on at
//! least 99.5 % of pixels; depth within 1 mm on at least 99 % of pixels. Skipped, with a notice,
//! where there is no GPU adapter.

use crate::common;

use nalgebra::{Isometry3, Point3, Vector3};
use pickmap::geometry::camera::{Camera, OrbitCamera};
use pickmap::kinematics::ur5;
use pickmap::render::{RenderOutput, Renderer};
use pickmap::scene::mesh::TriMesh;
use pickmap::scene::setup::StaticScene;
use pickmap::scene::texture::Texture;
use pickmap::scene::workcell::TOTE_FLOOR_TOP_M;
use pickmap::scene::{DrawItem, Material, ObjectSet, SceneSnapshot};

struct Difference {
    mean_levels: f64,
    colour_far_off: f64,
    mask_equal: f64,
    depth_within_1mm: f64,
}

fn difference(gpu: &RenderOutput, cpu: &RenderOutput) -> Difference {
    assert_eq!((gpu.width, gpu.height), (cpu.width, cpu.height));
    let pixels = (gpu.width * gpu.height) as usize;
    let (mut sum, mut far_off) = (0.0f64, 0usize);
    for (a, b) in gpu.rgba.chunks_exact(4).zip(cpu.rgba.chunks_exact(4)) {
        let d: Vec<i32> = (0..3).map(|c| (a[c] as i32 - b[c] as i32).abs()).collect();
        sum += d.iter().sum::<i32>() as f64;
        far_off += d.iter().any(|&v| v > 32) as usize;
    }
    let mask_equal = gpu
        .mask
        .iter()
        .zip(&cpu.mask)
        .filter(|(a, b)| a == b)
        .count();
    let depth_close = (gpu.depth_m.iter().zip(&cpu.depth_m))
        .filter(|(a, b)| (*a - *b).abs() <= 1e-3)
        .count();
    Difference {
        mean_levels: sum / (pixels * 3) as f64,
        colour_far_off: far_off as f64 / pixels as f64,
        mask_equal: mask_equal as f64 / pixels as f64,
        depth_within_1mm: depth_close as f64 / pixels as f64,
    }
}

fn assert_same(
    name: &str,
    gpu: &mut Renderer,
    cpu: &mut Renderer,
    snapshot: &SceneSnapshot,
    camera: &Camera,
) {
    let a = gpu.render(snapshot, camera).unwrap();
    let b = cpu.render(snapshot, camera).unwrap();
    let d = difference(&a, &b);
    eprintln!(
        "{name}: mean {:.3} levels, {:.3} % far off, mask {:.3} % equal, depth {:.3} % within 1 mm",
        d.mean_levels,
        100.0 * d.colour_far_off,
        100.0 * d.mask_equal,
        100.0 * d.depth_within_1mm
    );
    assert!(
        d.mean_levels <= 1.5,
        "{name}: mean {:.3} levels",
        d.mean_levels
    );
    assert!(
        d.colour_far_off <= 0.01,
        "{name}: {:.4} far off",
        d.colour_far_off
    );
    assert!(
        d.mask_equal >= 0.995,
        "{name}: mask {:.4} equal",
        d.mask_equal
    );
    assert!(
        d.depth_within_1mm >= 0.99,
        "{name}: depth {:.4} within 1 mm",
        d.depth_within_1mm
    );
    // Not an empty comparison: the image has content.
    let colours: std::collections::HashSet<&[u8]> = b.rgba.chunks_exact(4).collect();
    assert!(colours.len() > 20, "{name}: {} colours", colours.len());
}

/// A box with an 8 x 8 checkerboard texture, tilted so the texture is sampled between texels.
fn textured_box() -> DrawItem {
    let mut rgba = Vec::new();
    for y in 0..8 {
        for x in 0..8 {
            let on = (x + y) % 2 == 0;
            rgba.extend_from_slice(&if on {
                [230, 40, 30, 255]
            } else {
                [20, 60, 200, 255]
            });
        }
    }
    let pose = Isometry3::new(
        Vector3::new(0.52, -0.05, TOTE_FLOOR_TOP_M + 0.06),
        Vector3::new(0.3, 0.2, 0.7),
    );
    DrawItem {
        mesh: TriMesh::cuboid([0.12, 0.09, 0.05]),
        world_from_mesh: pose,
        material: Material {
            rgba: [1.0, 1.0, 1.0, 1.0],
            texture: Some(Texture::from_rgba(8, 8, rgba)),
        },
        mask_id: 3,
    }
}

#[test]
fn cpu_and_gpu_renderers_draw_the_same_images() {
    let Some(gpu) = common::gpu_or_skip("cpu_and_gpu_renderers_draw_the_same_images") else {
        return;
    };
    let mut gpu = Renderer::new(gpu);
    let mut cpu = Renderer::cpu();
    let top = Camera::homework_top_down();
    let set = ObjectSet::open(&common::assets().join("objects")).unwrap();
    let all = set.names.clone();
    for seed in [0, 1, 50_000_000] {
        let scene = StaticScene::build(&common::assets(), &set, &all, seed).unwrap();
        let name = format!("15 objects, seed {seed}");
        assert_same(&name, &mut gpu, &mut cpu, &scene.camera_snapshot(), &top);
    }
    let training: Vec<String> = set
        .names_in(pickmap::scene::object_set::Split::Train)
        .unwrap();
    let scene = StaticScene::build(&common::assets(), &set, &training, 7).unwrap();
    let snapshot = scene.camera_snapshot();
    assert_same(
        "training objects, seed 7",
        &mut gpu,
        &mut cpu,
        &snapshot,
        &top,
    );

    let workcell = common::workcell();
    let mut textured = workcell.environment_snapshot();
    textured.items.push(textured_box());
    assert_same("textured box", &mut gpu, &mut cpu, &textured, &top);

    let mut with_robot = snapshot.clone();
    with_robot.extend(workcell.robot_snapshot(&ur5::HOME_JOINTS_RAD, workcell.open_finger_m()));
    let view = OrbitCamera::default().camera(320, 240);
    assert_same("free view", &mut gpu, &mut cpu, &with_robot, &view);
    // An eye 7 cm from the textured box's centre, its corners nearer than the near plane (2 cm).
    let close = OrbitCamera {
        target_m: Point3::from(textured_box().world_from_mesh.translation.vector),
        distance_m: 0.07,
        ..OrbitCamera::default()
    }
    .camera(160, 120);
    textured.extend(workcell.robot_snapshot(&ur5::HOME_JOINTS_RAD, workcell.open_finger_m()));
    assert_same("near-plane cut", &mut gpu, &mut cpu, &textured, &close);
}
