//! `pickmap render`: the camera observation of objects standing in tote 1 (RGB, depth, mask files),
//! and optionally a free view of the whole workcell with the robot at home.

use std::path::{Path, PathBuf};

use super::{RenderDevice, RenderError, Renderer};
use crate::geometry::camera::{Camera, OrbitCamera};
use crate::geometry::observation::ObservationError;
use crate::kinematics::ur5;
use crate::scene::ObjectSet;
use crate::scene::setup::{SetupError, StaticScene};

#[derive(Debug, thiserror::Error)]
pub enum SceneImagesError {
    #[error("building the scene: {0}")]
    Setup(#[from] SetupError),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error(transparent)]
    Observation(#[from] ObservationError),
    #[error("cannot write {path}: {source}")]
    Write {
        path: PathBuf,
        source: image::ImageError,
    },
}

/// Places `names` of `set` upright in tote 1 with `seed`, renders the observation into `out`, and,
/// with `view_size`, `out/view.png`. Returns the files written; object `i` has mask id `i + 1`.
pub fn write_scene_images(
    device: RenderDevice,
    assets: &Path,
    set: &ObjectSet,
    names: &[String],
    seed: u64,
    out: &Path,
    view_size: Option<(u32, u32)>,
) -> Result<Vec<PathBuf>, SceneImagesError> {
    let scene = StaticScene::build(assets, set, names, seed)?;
    let mut renderer = Renderer::new(device);
    let observation = renderer.observe(&scene.camera_snapshot(), &Camera::homework_top_down())?;
    let mut written = observation.save(out)?;
    if let Some((w, h)) = view_size {
        let mut snapshot = scene.camera_snapshot();
        snapshot.extend(
            scene
                .workcell
                .robot_snapshot(&ur5::HOME_JOINTS_RAD, scene.workcell.open_finger_m()),
        );
        let view = renderer.render_view(&snapshot, &OrbitCamera::default().camera(w, h))?;
        let path = out.join("view.png");
        view.save(&path).map_err(|source| SceneImagesError::Write {
            path: path.clone(),
            source,
        })?;
        written.push(path);
    }
    Ok(written)
}
