//! Oracle labels in clutter (`pickmap collect`): bins of several objects emptied by the oracle, every
//! grasp that lifts the object it aimed at saved as a label in the homework format, so a model can be
//! trained on crowded bins and not only on the homework's one-object scenes.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::camera::Camera;
use crate::dataset::labels::{LABELS_FILE, Labels, LabelsError, image_name, save_png_atomic};
use crate::oracle_picker::{OraclePicker, PickAttempt, PickError};
use crate::render::Renderer;
use crate::sim::{Sim, SimError};

#[derive(Debug, Clone)]
pub struct CollectConfig {
    /// Objects dropped into every scene.
    pub objects: Vec<String>,
    /// Scenes, with seeds `first_seed`, `first_seed + 1`, ...
    pub scenes: usize,
    pub first_seed: u64,
    /// Attempts per scene before the next scene starts.
    pub attempts_per_scene: usize,
    /// Labels to start from (copied into `out_dir`), e.g. the homework's 60.
    pub base_dir: Option<PathBuf>,
    pub out_dir: PathBuf,
}

#[derive(Debug, thiserror::Error)]
pub enum CollectError {
    #[error(
        "{path} already exists: collect writes a fresh labels folder (remove it or pick another --out)"
    )]
    OutputExists { path: PathBuf },
    #[error("base label {index} of {object} has no image at {path}: {source}")]
    BaseImage {
        object: String,
        index: usize,
        path: PathBuf,
        source: std::io::Error,
    },
    #[error(transparent)]
    Labels(#[from] LabelsError),
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error(transparent)]
    Pick(#[from] PickError),
}

/// Counts of a collection run.
#[derive(Debug, Clone, Default, Serialize)]
pub struct CollectReport {
    pub scenes: usize,
    pub attempts: usize,
    /// Grasps that lifted the object they aimed at (each one a new label).
    pub labels_added: usize,
    /// Grasps that lifted a different object than the one aimed at (not labels).
    pub wrong_object: usize,
    /// Labels copied from the base folder.
    pub base_labels: usize,
    /// New labels per object.
    pub added_by_object: BTreeMap<String, usize>,
    /// Objects left in tote 1 at the end of each scene.
    pub left_per_scene: Vec<usize>,
}

/// One attempt, for progress reports.
#[derive(Debug, Clone)]
pub struct CollectProgress {
    pub scene: usize,
    pub seed: u64,
    pub attempt: usize,
    pub target: Option<String>,
    pub labelled: bool,
}

/// Copies the base labels (json and images) into `out_dir`, then empties `config.scenes` seeded bins
/// with the oracle, saving each success at once (image, then labels.json, both atomically).
pub fn collect_clutter_labels(
    sim: &mut Sim,
    renderer: &mut Renderer,
    config: &CollectConfig,
    mut progress: impl FnMut(&CollectProgress),
) -> Result<CollectReport, CollectError> {
    let out_json = config.out_dir.join(LABELS_FILE);
    if out_json.exists() {
        return Err(CollectError::OutputExists { path: out_json });
    }
    let mut report = CollectReport::default();
    let mut labels = match &config.base_dir {
        Some(base) => copy_base(base, &config.out_dir)?,
        None => Labels::default(),
    };
    report.base_labels = labels.total();
    labels.save(&config.out_dir)?;
    let camera = Camera::homework_top_down();
    for scene in 0..config.scenes {
        let seed = config.first_seed + scene as u64;
        sim.reset(seed, &config.objects)?;
        let mut picker = OraclePicker::new(config.objects.len());
        for attempt in 0..config.attempts_per_scene {
            let (obs, outcome) = picker.attempt_observed(sim, renderer, &camera)?;
            let PickAttempt::Tried {
                mask_id,
                image_grasp,
                grasp,
                ..
            } = outcome
            else {
                break;
            };
            report.attempts += 1;
            let target = sim
                .objects()
                .iter()
                .find(|o| o.mask_id == mask_id)
                .map(|o| o.name.clone());
            let labelled = grasp.success && grasp.object.is_some() && grasp.object == target;
            if grasp.success && !labelled {
                report.wrong_object += 1;
            }
            if let (true, Some(name)) = (labelled, &target) {
                let index = labels.count(name);
                save_png_atomic(
                    &config.out_dir.join(image_name(name, index)),
                    &obs.rgb_image(),
                )?;
                labels
                    .by_object
                    .entry(name.clone())
                    .or_default()
                    .push(image_grasp);
                labels.save(&config.out_dir)?;
                report.labels_added += 1;
                *report.added_by_object.entry(name.clone()).or_default() += 1;
            }
            progress(&CollectProgress {
                scene,
                seed,
                attempt,
                target,
                labelled,
            });
        }
        report.left_per_scene.push(sim.counts().in_tote_1);
        report.scenes += 1;
    }
    Ok(report)
}

/// Copies `base/labels.json` and every labelled image into `out`; returns the labels.
fn copy_base(base: &Path, out: &Path) -> Result<Labels, CollectError> {
    let labels = Labels::load(base)?;
    for (object, grasps) in &labels.by_object {
        for index in 0..grasps.len() {
            let name = image_name(object, index);
            let from = base.join(&name);
            let bytes = std::fs::read(&from).map_err(|source| CollectError::BaseImage {
                object: object.clone(),
                index,
                path: from.clone(),
                source,
            })?;
            crate::dataset::labels::write_atomic(&out.join(&name), &bytes)?;
        }
    }
    Ok(labels)
}
