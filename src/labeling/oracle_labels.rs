//! Oracle labeling (headless): the homework's labeling loop with the oracle in the person's place.
//!
//! Label `i` of object `n` (its index in the object list) comes from the scene with seed `n*100 + i`;
//! a failed grasp resets the same scene and tries the oracle's next candidate. Only successes are saved,
//! each at once and atomically; existing labels are resumed. A scene whose candidates all fail is skipped
//! (logged) and the next seed is used for that label.

use std::path::PathBuf;

use serde::Serialize;

use crate::dataset::labels::{LABELS_FILE, Labels, LabelsError, image_name, save_frame_atomic};
use crate::evaluation::attempt::{AttemptError, AttemptRecord, AttemptSpec, run_attempt};
use crate::evaluation::protocol;
use crate::geometry::camera::Camera;
use crate::geometry::observation::Observation;
use crate::policy::{Explanation, OraclePolicy};
use crate::render::{RenderError, Renderer};
use crate::sim::task::FailureReason;
use crate::sim::{Sim, SimError};

#[derive(Debug, Clone)]
pub struct LabelingConfig {
    pub objects: Vec<String>,
    pub per_object: usize,
    pub out_dir: PathBuf,
    /// Candidates tried on one scene before it is skipped.
    pub max_tries: usize,
    /// Scenes skipped before the object is given up.
    pub max_skips: usize,
}

/// Per-object counts of a labeling run.
#[derive(Debug, Clone, Default, Serialize)]
pub struct ObjectLabelStats {
    pub name: String,
    /// Labels on disk at the end.
    pub labels: usize,
    /// Labels made in this run.
    pub new_labels: usize,
    /// Scenes attempted in this run.
    pub scenes: usize,
    /// Scenes whose first grasp succeeded.
    pub first_try_successes: usize,
    /// Of the homework's scenes (seeds `n*100 + i`, `i < per_object`) attempted in this run, and how
    /// many of those succeeded at the first grasp.
    pub homework_scenes: usize,
    pub homework_first_try: usize,
    pub attempts: usize,
    pub skipped_scenes: Vec<u64>,
    pub missed: usize,
    pub slipped: usize,
    pub unreachable: usize,
    pub collision: usize,
}

#[derive(Debug, thiserror::Error)]
pub enum LabelingError {
    #[error(transparent)]
    Labels(#[from] LabelsError),
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error(transparent)]
    Attempt(#[from] AttemptError),
    #[error(
        "{labels} lists label {index} of {object}, but its image {path} is missing: restore the image, or remove that object's labels from labels.json (or use a fresh folder) to label it again"
    )]
    MissingImage {
        labels: std::path::PathBuf,
        object: String,
        index: usize,
        path: std::path::PathBuf,
    },
}

/// One labeled or failed scene, for progress reports.
#[derive(Debug, Clone)]
pub struct SceneReport {
    pub object: String,
    pub label_index: usize,
    pub seed: u64,
    pub tries: usize,
    pub success: bool,
}

/// Runs oracle labeling; `progress` hears about every scene.
pub fn label_with_oracle(
    sim: &mut Sim,
    renderer: &mut Renderer,
    config: &LabelingConfig,
    mut progress: impl FnMut(&SceneReport),
) -> Result<Vec<ObjectLabelStats>, LabelingError> {
    let camera = Camera::homework_top_down();
    crate::util::fs::remove_stale_temporaries(&config.out_dir);
    let mut labels = Labels::load(&config.out_dir)?;
    // Resuming pairs each listed label with its image: one missing would leave a label without a
    // picture (or, relabeled, with another scene's picture).
    for name in &config.objects {
        for index in 0..labels.count(name) {
            let path = config.out_dir.join(image_name(name, index));
            if !path.is_file() {
                return Err(LabelingError::MissingImage {
                    labels: config.out_dir.join(LABELS_FILE),
                    object: name.clone(),
                    index,
                    path,
                });
            }
        }
    }
    let mut all_stats = Vec::new();
    for (n, name) in config.objects.iter().enumerate() {
        let mut stats = ObjectLabelStats {
            name: name.clone(),
            ..Default::default()
        };
        let mut scene_index = labels.count(name);
        while labels.count(name) < config.per_object
            && stats.skipped_scenes.len() < config.max_skips
        {
            let label_index = labels.count(name);
            let seed = protocol::label_seed(n, scene_index);
            let homework = protocol::is_homework_label_scene(scene_index, config.per_object);
            scene_index += 1;
            stats.scenes += 1;
            let first_before = stats.first_try_successes;
            let (success, tries) = label_scene(
                sim,
                renderer,
                &camera,
                name,
                seed,
                config,
                &mut stats,
                |observation| {
                    let rgb_name = image_name(name, label_index);
                    save_frame_atomic(&config.out_dir, &rgb_name, observation, &camera)
                },
                &mut labels,
            )?;
            if homework {
                stats.homework_scenes += 1;
                stats.homework_first_try += stats.first_try_successes - first_before;
            }
            if !success {
                stats.skipped_scenes.push(seed);
                tracing::warn!(object = %name, seed, "no oracle candidate succeeded on this scene; skipping it");
            }
            progress(&SceneReport {
                object: name.clone(),
                label_index,
                seed,
                tries,
                success,
            });
        }
        stats.labels = labels.count(name);
        all_stats.push(stats);
    }
    Ok(all_stats)
}

/// Tries the oracle's candidates on the scene with `seed`, one per reset of the same scene (the
/// oracle takes its next candidate after each failure), until one lifts `name` or `max_tries` or the
/// candidates run out. Returns whether a label was saved and the tries made.
#[allow(clippy::too_many_arguments)]
fn label_scene(
    sim: &mut Sim,
    renderer: &mut Renderer,
    camera: &Camera,
    name: &str,
    seed: u64,
    config: &LabelingConfig,
    stats: &mut ObjectLabelStats,
    save_image: impl Fn(&Observation) -> Result<(), LabelsError>,
    labels: &mut Labels,
) -> Result<(bool, usize), LabelingError> {
    let mut oracle = OraclePolicy::clear_candidates_only();
    let mut tries: Vec<AttemptRecord> = Vec::new();
    while tries.len() < config.max_tries {
        sim.reset(seed, &[name.to_string()])?; // the same scene again
        let spec = AttemptSpec {
            index: tries.len(),
            target_object: Some(name.to_string()),
            scene_seed: seed,
            place: false,
            visualisation: None,
        };
        let Some(attempt) = run_attempt(
            sim,
            renderer,
            camera,
            &mut oracle,
            &tries,
            &spec,
            &mut |_| {},
        )?
        else {
            break; // no candidate at all
        };
        stats.attempts += 1;
        let record = attempt.record;
        if record.success && record.object.as_deref() == Some(name) {
            if tries.is_empty() {
                stats.first_try_successes += 1;
            }
            save_image(&attempt.observation)?;
            labels
                .by_object
                .entry(name.to_string())
                .or_default()
                .push(record.image_grasp);
            labels.save(&config.out_dir)?;
            stats.new_labels += 1;
            return Ok((true, tries.len() + 1));
        }
        match record.failure_reason {
            Some(FailureReason::Slipped) => stats.slipped += 1,
            Some(FailureReason::Unreachable) => stats.unreachable += 1,
            Some(FailureReason::Collision) => stats.collision += 1,
            // Missed, held nothing new (something else, or an object wedged from before), or no
            // usable pixel.
            _ => stats.missed += 1,
        }
        let candidates = match &attempt.choice.explanation {
            Explanation::Candidates { list, .. } => list.len(),
            _ => usize::MAX,
        };
        tries.push(record);
        if tries.len() >= candidates {
            break; // every candidate tried once
        }
    }
    Ok((false, tries.len()))
}

/// A labeling run's table: one row per object, then the first-try success of the homework's scenes
/// and of all scenes tried.
pub struct LabelingTable<'a> {
    pub stats: &'a [ObjectLabelStats],
    pub per_object: usize,
}

impl std::fmt::Display for LabelingTable<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "{:<18} {:>6} {:>4} {:>7} {:>10} {:>8} {:>7} {:>7} {:>6} {:>6}",
            "object",
            "labels",
            "new",
            "scenes",
            "first-try",
            "attempts",
            "missed",
            "slipped",
            "unreach",
            "collis"
        )?;
        let (mut scenes, mut first, mut hw_scenes, mut hw_first) = (0, 0, 0, 0);
        for s in self.stats {
            scenes += s.scenes;
            first += s.first_try_successes;
            hw_scenes += s.homework_scenes;
            hw_first += s.homework_first_try;
            writeln!(
                f,
                "{:<18} {:>6} {:>4} {:>7} {:>10} {:>8} {:>7} {:>7} {:>6} {:>6}",
                s.name,
                s.labels,
                s.new_labels,
                s.scenes,
                s.first_try_successes,
                s.attempts,
                s.missed,
                s.slipped,
                s.unreachable,
                s.collision
            )?;
        }
        if scenes > 0 {
            write!(
                f,
                "first-try success: {hw_first}/{hw_scenes} = {:.1}% of the homework scenes (seeds n*100+i, i < {}), {first}/{scenes} = {:.1}% of all scenes tried",
                100.0 * hw_first as f64 / hw_scenes.max(1) as f64,
                self.per_object,
                100.0 * first as f64 / scenes as f64,
            )?;
        }
        Ok(())
    }
}

impl std::fmt::Display for SceneReport {
    /// What happened on the scene, e.g. `seed 2 labeled after 1 try`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "seed {} {} after {} tr{}",
            self.seed,
            if self.success { "labeled" } else { "skipped" },
            self.tries,
            if self.tries == 1 { "y" } else { "ies" }
        )
    }
}
