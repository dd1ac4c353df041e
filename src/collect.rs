//! Labels from trials in clutter (`pickmap collect`): bins of several objects emptied by the oracle
//! (every lift of the object it aimed at is a label) or by a trained model trying grasps itself
//! (self-supervised: every lift is a label), saved in the homework format, so a model can be trained
//! on crowded bins and not only on the homework's one-object scenes. Grasps that missed, slipped or
//! collided are kept too, in `failures.json` (negatives for training).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::camera::Camera;
use crate::dataset::labels::{
    FAILURES_FILE, LABELS_FILE, Labels, LabelsError, failure_image_name, image_name,
    save_png_atomic,
};
use crate::eval::pass_over_unexecutable;
use crate::grasp::ImageGrasp;
use crate::model::Net;
use crate::model::predict::predict;
use crate::observation::Observation;
use crate::oracle_picker::{OraclePicker, PickAttempt, PickError};
use crate::render::Renderer;
use crate::sim::task::{FailureReason, GraspOutcome};
use crate::sim::{Sim, SimError};

#[derive(Debug, Clone)]
pub struct CollectConfig {
    /// Objects dropped into every scene.
    pub objects: Vec<String>,
    /// Domain randomisation: `extras_per_scene` of these (distinct, drawn with the scene's seed) join
    /// each scene's objects.
    pub extra_objects: Vec<String>,
    pub extras_per_scene: usize,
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
    #[error(transparent)]
    Render(#[from] crate::render::RenderError),
    #[error("the model failed on attempt {attempt} of bin {scene}: {source}")]
    Model {
        scene: usize,
        attempt: usize,
        source: candle_core::Error,
    },
}

/// Who chooses the grasps.
pub enum CollectPolicy {
    /// The oracle (ground truth); a label needs the lifted object to be the one it aimed at.
    Oracle,
    /// A trained network, with failure suppression over its last `n_past_actions` attempts in the
    /// bin; any lift is a label (the robot's own successful trial).
    Model {
        net: Box<Net>,
        n_past_actions: usize,
    },
}

/// One attempt of either policy.
struct Trial {
    observation: Observation,
    grasp: ImageGrasp,
    /// The object the policy aimed at, when it knows (the oracle).
    aimed_at: Option<String>,
    /// None when the grasp pixel had no usable depth (nothing was executed).
    outcome: Option<GraspOutcome>,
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
    /// Failed grasps saved in failures.json, per reason (missed, slipped, collision); unreachable
    /// and stuck-in-gripper attempts say nothing about the pixel and are not kept.
    pub failures_by_reason: BTreeMap<String, usize>,
    /// Failures copied from the base folder.
    pub base_failures: usize,
    /// Objects left in tote 1 at the end of each scene.
    pub left_per_scene: Vec<usize>,
    /// Objects dropped into the scenes, all together.
    pub objects_dropped: usize,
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
    progress: impl FnMut(&CollectProgress),
) -> Result<CollectReport, CollectError> {
    collect_labels(sim, renderer, config, &mut CollectPolicy::Oracle, progress)
}

/// [`collect_clutter_labels`] with any [`CollectPolicy`].
pub fn collect_labels(
    sim: &mut Sim,
    renderer: &mut Renderer,
    config: &CollectConfig,
    policy: &mut CollectPolicy,
    mut progress: impl FnMut(&CollectProgress),
) -> Result<CollectReport, CollectError> {
    let out_json = config.out_dir.join(LABELS_FILE);
    if out_json.exists() {
        return Err(CollectError::OutputExists { path: out_json });
    }
    let mut report = CollectReport::default();
    let (mut labels, mut failures) = match &config.base_dir {
        Some(base) => (
            copy_base(base, &config.out_dir, LABELS_FILE, image_name)?,
            copy_base(base, &config.out_dir, FAILURES_FILE, failure_image_name)?,
        ),
        None => (Labels::default(), Labels::default()),
    };
    report.base_labels = labels.total();
    report.base_failures = failures.total();
    failures.save_file(&config.out_dir, FAILURES_FILE)?;
    labels.save(&config.out_dir)?;
    let camera = Camera::homework_top_down();
    for scene in 0..config.scenes {
        let seed = config.first_seed + scene as u64;
        let objects = scene_objects(config, seed);
        sim.reset(seed, &objects)?;
        report.objects_dropped += objects.len();
        let mut picker = OraclePicker::new(objects.len());
        let mut past: Vec<ImageGrasp> = Vec::new();
        for attempt in 0..config.attempts_per_scene {
            let trial = match policy {
                CollectPolicy::Oracle => match picker.attempt_observed(sim, renderer, &camera)? {
                    (_, PickAttempt::NoPick) => None,
                    (
                        observation,
                        PickAttempt::Tried {
                            mask_id,
                            image_grasp,
                            grasp,
                            ..
                        },
                    ) => Some(Trial {
                        observation,
                        grasp: image_grasp,
                        aimed_at: sim.object_name_for_mask(mask_id).map(str::to_string),
                        outcome: Some(grasp),
                    }),
                },
                // Like empty_bin, the model stops when tote 1 is empty (the oracle stops when it
                // sees nothing it can grasp).
                CollectPolicy::Model { .. } if sim.counts().in_tote_1 == 0 => None,
                CollectPolicy::Model {
                    net,
                    n_past_actions,
                } => {
                    let observation = renderer.observe(&sim.snapshot(false), &camera)?;
                    let recent = &past[past.len().saturating_sub(*n_past_actions)..];
                    let mut prediction =
                        predict(net, &observation.rgb_image(), recent).map_err(|source| {
                            CollectError::Model {
                                scene,
                                attempt,
                                source,
                            }
                        })?;
                    // As in eval: picks the arm cannot make give way to the next best.
                    pass_over_unexecutable(&mut prediction, &observation, &camera, sim, recent);
                    let grasp = prediction.grasp;
                    past.push(grasp);
                    let outcome = observation.world_grasp(&camera, &grasp).ok().map(|world| {
                        let outcome = sim.execute_grasp(&world);
                        if outcome.success {
                            sim.execute_place();
                        }
                        outcome
                    });
                    Some(Trial {
                        observation,
                        grasp,
                        aimed_at: None,
                        outcome,
                    })
                }
            };
            let Some(trial) = trial else { break };
            report.attempts += 1;
            let lifted = trial
                .outcome
                .as_ref()
                .filter(|o| o.success)
                .and_then(|o| o.object.clone());
            let labelled = match (&lifted, &trial.aimed_at) {
                (Some(held), Some(aimed)) => held == aimed,
                (Some(_), None) => true,
                (None, _) => false,
            };
            if lifted.is_some() && !labelled {
                report.wrong_object += 1;
            }
            // Unreachable and stuck-in-gripper attempts say nothing about the pixel tried.
            let failure = (trial.outcome.as_ref().and_then(|o| o.reason)).filter(|r| {
                matches!(
                    r,
                    FailureReason::Missed | FailureReason::Slipped | FailureReason::Collision
                )
            });
            let append =
                |list: &mut Labels, file, name_of: fn(&str, usize) -> String, key: &str| {
                    save_png_atomic(
                        &config.out_dir.join(name_of(key, list.count(key))),
                        &trial.observation.rgb_image(),
                    )?;
                    list.by_object
                        .entry(key.to_string())
                        .or_default()
                        .push(trial.grasp);
                    list.save_file(&config.out_dir, file)
                };
            if let Some(reason) = failure {
                append(
                    &mut failures,
                    FAILURES_FILE,
                    failure_image_name,
                    reason.name(),
                )?;
                *report
                    .failures_by_reason
                    .entry(reason.name().to_string())
                    .or_default() += 1;
            }
            if let (true, Some(name)) = (labelled, &lifted) {
                append(&mut labels, LABELS_FILE, image_name, name)?;
                report.labels_added += 1;
                *report.added_by_object.entry(name.clone()).or_default() += 1;
            }
            progress(&CollectProgress {
                scene,
                seed,
                attempt,
                target: trial.aimed_at.or(lifted),
                labelled,
            });
        }
        report.left_per_scene.push(sim.counts().in_tote_1);
        report.scenes += 1;
    }
    Ok(report)
}

/// The objects of the scene with `seed`: the config's, then its seeded draw of extras.
pub fn scene_objects(config: &CollectConfig, seed: u64) -> Vec<String> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = config.extras_per_scene.min(config.extra_objects.len());
    let extras = rand::seq::index::sample(&mut rng, config.extra_objects.len(), n);
    (config.objects.iter().cloned())
        .chain(extras.iter().map(|i| config.extra_objects[i].clone()))
        .collect()
}

/// Copies `base/<file>` (labels.json or failures.json; a missing file is an empty set) and every
/// image it names into `out`; returns its contents.
fn copy_base(
    base: &Path,
    out: &Path,
    file: &str,
    image_name: fn(&str, usize) -> String,
) -> Result<Labels, CollectError> {
    let labels = Labels::load_file(base, file)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    fn config(extras: usize) -> CollectConfig {
        CollectConfig {
            objects: vec!["YcbHammer".into(), "YcbPowerDrill".into()],
            extra_objects: (0..10).map(|i| format!("Proc{i:03}")).collect(),
            extras_per_scene: extras,
            scenes: 1,
            first_seed: 0,
            attempts_per_scene: 1,
            base_dir: None,
            out_dir: PathBuf::new(),
        }
    }

    #[test]
    fn scene_objects_add_distinct_seeded_extras() {
        assert_eq!(scene_objects(&config(0), 5), ["YcbHammer", "YcbPowerDrill"]);
        let a = scene_objects(&config(4), 5);
        assert_eq!(a.len(), 6);
        assert_eq!(&a[..2], ["YcbHammer", "YcbPowerDrill"]);
        let mut extras = a[2..].to_vec();
        extras.sort();
        extras.dedup();
        assert_eq!(extras.len(), 4, "distinct: {a:?}");
        assert_eq!(a, scene_objects(&config(4), 5), "same seed, same draw");
        let draws: std::collections::BTreeSet<Vec<String>> =
            (0..8).map(|seed| scene_objects(&config(4), seed)).collect();
        assert!(draws.len() >= 6, "seeds draw different extras: {draws:?}");
        // More extras than there are: all of them.
        assert_eq!(scene_objects(&config(50), 1).len(), 12);
    }
}
