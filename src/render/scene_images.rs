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
    #[error(transparent)]
    Fs(#[from] crate::util::fs::FsError),
}

/// What `pickmap render` wrote: the objects (object `i` has mask id `i + 1`) and the files.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneImages {
    pub seed: u64,
    pub names: Vec<String>,
    pub written: Vec<PathBuf>,
}

impl std::fmt::Display for SceneImages {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let legend: Vec<String> = (self.names.iter().enumerate())
            .map(|(i, n)| format!("{}={n}", i + 1))
            .collect();
        write!(
            f,
            "seed {}: {} objects (mask ids {})",
            self.seed,
            self.names.len(),
            legend.join(", ")
        )?;
        for path in &self.written {
            write!(f, "\nwrote {}", path.display())?;
        }
        Ok(())
    }
}

/// Places `names` of `set` upright in tote 1 with `seed`, renders the observation into `out`, and,
/// with `view_size`, `out/view.png`.
pub fn write_scene_images(
    device: RenderDevice,
    assets: &Path,
    set: &ObjectSet,
    names: &[String],
    seed: u64,
    out: &Path,
    view_size: Option<(u32, u32)>,
) -> Result<SceneImages, SceneImagesError> {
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
        crate::util::fs::save_png_atomic(&path, &view)?;
        written.push(path);
    }
    Ok(SceneImages {
        seed,
        names: names.to_vec(),
        written,
    })
}
