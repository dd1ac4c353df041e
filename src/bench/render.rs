//! `bench render`: the median time of one 128 x 128 observation and of a 640 x 480 free view.

use std::path::Path;
use std::time::Instant;

use super::{BenchError, percentile};
use crate::geometry::camera::{Camera, OrbitCamera};
use crate::kinematics::ur5;
use crate::render::{RenderDevice, Renderer};
use crate::scene::setup::StaticScene;
use crate::scene::{ObjectSet, SceneSnapshot};

/// What the PyBullet camera of the reference system took for one observation on this machine (ms).
pub const PYBULLET_OBSERVATION_MS: f64 = 134.0;

/// Sorted render times (ms) of the observation and of the free view.
#[derive(Debug, Clone)]
pub struct RenderTimings {
    pub observation_ms: Vec<f64>,
    pub view_ms: Vec<f64>,
    pub draw_items: usize,
    pub objects: usize,
    pub device: String,
}

/// Renders every object of `set` dropped with `seed`, `iterations` times after one warm-up.
pub fn time_rendering(
    device: RenderDevice,
    assets: &Path,
    set: &ObjectSet,
    iterations: usize,
    seed: u64,
) -> Result<RenderTimings, BenchError> {
    let scene = StaticScene::build(assets, set, &set.names, seed)?;
    let snapshot = scene.camera_snapshot();
    let mut renderer = Renderer::new(device);
    let mut time_ms = |snapshot: &SceneSnapshot, camera: &Camera| -> Result<Vec<f64>, BenchError> {
        renderer.render(snapshot, camera)?; // warm-up: uploads meshes, builds targets
        let mut times_ms = Vec::with_capacity(iterations);
        for _ in 0..iterations.max(1) {
            let start = Instant::now();
            std::hint::black_box(renderer.render(snapshot, camera)?);
            times_ms.push(start.elapsed().as_secs_f64() * 1e3);
        }
        times_ms.sort_by(f64::total_cmp);
        Ok(times_ms)
    };
    let observation_ms = time_ms(&snapshot, &Camera::homework_top_down())?;
    let mut with_robot = snapshot.clone();
    with_robot.extend(
        scene
            .workcell
            .robot_snapshot(&ur5::HOME_JOINTS_RAD, scene.workcell.open_finger_m()),
    );
    let view_ms = time_ms(&with_robot, &OrbitCamera::default().camera(640, 480))?;
    Ok(RenderTimings {
        observation_ms,
        view_ms,
        draw_items: snapshot.items.len(),
        objects: scene.objects.len(),
        device: renderer.device().describe(),
    })
}

impl std::fmt::Display for RenderTimings {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (obs, view) = (&self.observation_ms, &self.view_ms);
        writeln!(
            f,
            "observation 128x128 (rgb+depth+mask, {} draw items, {} objects) on {}:",
            self.draw_items, self.objects, self.device
        )?;
        writeln!(
            f,
            "  median {:.3} ms, p10 {:.3} ms, p90 {:.3} ms over {} renders",
            percentile(obs, 0.5),
            percentile(obs, 0.1),
            percentile(obs, 0.9),
            obs.len()
        )?;
        writeln!(
            f,
            "  reference PyBullet camera here: {PYBULLET_OBSERVATION_MS:.0} ms -> {:.0}x faster",
            PYBULLET_OBSERVATION_MS / percentile(obs, 0.5)
        )?;
        write!(
            f,
            "free view 640x480 with the robot: median {:.3} ms, p90 {:.3} ms",
            percentile(view, 0.5),
            percentile(view, 0.9)
        )
    }
}
