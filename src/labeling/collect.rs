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

use crate::dataset::labels::{
    FAILURES_FILE, LABELS_FILE, Labels, LabelsError, failure_image_name, height_image_name,
    image_name, save_frame_atomic,
};
use crate::evaluation::attempt::{Attempt, AttemptError, BinObserver, BinSpec, run_bin};
use crate::geometry::camera::Camera;
use crate::policy::{OraclePolicy, Policy};
use crate::render::Renderer;
use crate::sim::Sim;
use crate::sim::task::FailureReason;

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
    Fs(#[from] crate::util::fs::FsError),
    #[error(transparent)]
    Attempt(#[from] AttemptError),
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
    collect_labels(
        sim,
        renderer,
        config,
        &mut OraclePolicy::bin_picker(),
        progress,
    )
}

/// [`collect_clutter_labels`] with any policy. A policy that names the object it aimed at (the
/// oracle) makes a label only when it lifted that object; for the others (a trained network trying
/// grasps itself) every lift is a label.
pub fn collect_labels(
    sim: &mut Sim,
    renderer: &mut Renderer,
    config: &CollectConfig,
    policy: &mut dyn Policy,
    mut progress: impl FnMut(&CollectProgress),
) -> Result<CollectReport, CollectError> {
    crate::util::fs::remove_stale_temporaries(&config.out_dir);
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
        report.objects_dropped += objects.len();
        let bin = BinSpec {
            seed,
            objects: &objects,
            attempts: config.attempts_per_scene,
            visualisation_dir: None,
        };
        let mut saver = LabelSaver {
            config,
            labels: &mut labels,
            failures: &mut failures,
            report: &mut report,
            scene,
            seed,
            progress: &mut progress,
        };
        run_bin(sim, renderer, &camera, policy, &bin, &mut saver)?;
        report.left_per_scene.push(sim.counts().in_tote_1);
        report.scenes += 1;
    }
    Ok(report)
}

/// Saves each attempt of a bin as it finishes: a lift as a label, a telling failure in failures.json.
struct LabelSaver<'a, P> {
    config: &'a CollectConfig,
    labels: &'a mut Labels,
    failures: &'a mut Labels,
    report: &'a mut CollectReport,
    scene: usize,
    seed: u64,
    progress: &'a mut P,
}

impl<P: FnMut(&CollectProgress)> BinObserver<CollectError> for LabelSaver<'_, P> {
    fn attempt(&mut self, attempt: &Attempt, _sim: &Sim) -> Result<(), CollectError> {
        let record = &attempt.record;
        self.report.attempts += 1;
        let lifted = record.object.clone().filter(|_| record.success);
        let labelled = match (&lifted, attempt.choice.target_mask) {
            (Some(held), Some(_)) => record.aimed_at.as_ref() == Some(held),
            (Some(_), None) => true,
            (None, _) => false,
        };
        if lifted.is_some() && !labelled {
            self.report.wrong_object += 1;
        }
        // Unreachable and stuck-in-gripper attempts say nothing about the pixel tried.
        let failure = record.failure_reason.filter(|r| {
            matches!(
                r,
                FailureReason::Missed | FailureReason::Slipped | FailureReason::Collision
            )
        });
        let out_dir = &self.config.out_dir;
        let camera = Camera::homework_top_down();
        let append = |list: &mut Labels, file, name_of: fn(&str, usize) -> String, key: &str| {
            let rgb_name = name_of(key, list.count(key));
            save_frame_atomic(out_dir, &rgb_name, &attempt.observation, &camera)?;
            list.by_object
                .entry(key.to_string())
                .or_default()
                .push(record.image_grasp);
            list.save_file(out_dir, file)
        };
        if let Some(reason) = failure {
            append(
                self.failures,
                FAILURES_FILE,
                failure_image_name,
                reason.name(),
            )?;
            *(self.report.failures_by_reason)
                .entry(reason.name().to_string())
                .or_default() += 1;
        }
        if let (true, Some(name)) = (labelled, &lifted) {
            append(self.labels, LABELS_FILE, image_name, name)?;
            self.report.labels_added += 1;
            *self.report.added_by_object.entry(name.clone()).or_default() += 1;
        }
        (self.progress)(&CollectProgress {
            scene: self.scene,
            seed: self.seed,
            attempt: record.index,
            target: record.aimed_at.clone().or(lifted),
            labelled,
        });
        Ok(())
    }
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
            crate::util::fs::write_atomic(&out.join(&name), &bytes)?;
            // The homework's folders have no height images; copy those that exist.
            let height = height_image_name(&name);
            if let Ok(bytes) = std::fs::read(base.join(&height)) {
                crate::util::fs::write_atomic(&out.join(&height), &bytes)?;
            }
        }
    }
    Ok(labels)
}

/// The objects of a collection run from what the command line names: the requested objects (or the
/// set's training split without its procedural objects), and, with `extras_per_scene`, every
/// procedural object of the set as the pool of extras.
pub fn collect_objects(
    set: &crate::scene::ObjectSet,
    requested: &[String],
    extras_per_scene: usize,
) -> Result<(Vec<String>, Vec<String>), crate::scene::SceneError> {
    use crate::scene::procedural::PROCEDURAL_PREFIX;
    let is_procedural = |n: &String| n.starts_with(PROCEDURAL_PREFIX);
    let mut objects = set.resolve_or_training(requested)?;
    if requested.is_empty() {
        objects.retain(|n| !is_procedural(n));
    }
    let extras: Vec<String> = match extras_per_scene {
        0 => Vec::new(),
        _ => set
            .names
            .iter()
            .filter(|n| is_procedural(n))
            .cloned()
            .collect(),
    };
    if extras.len() < extras_per_scene {
        return Err(crate::scene::SceneError::ObjectSet {
            dir: set.dir.clone(),
            message: format!(
                "--extras-per-scene {extras_per_scene} needs at least that many {PROCEDURAL_PREFIX}* \
                 objects (the set has {}; write a set with `pickmap make-objects --out DIR` and pass \
                 --object-set DIR)",
                extras.len()
            ),
        });
    }
    Ok((objects, extras))
}

/// The grasp chooser of a collection run: the oracle, or (self-supervised) the affordance checkpoint
/// at `checkpoint` with failure suppression of the last `n_past_actions` attempts, a memory of
/// failed grasps and grasps drawn from its heat maps at `temperature` (0: their argmax). It has no
/// clearance check: the grasps that check would pass over are negatives worth collecting.
pub fn collect_policy(
    checkpoint: Option<&std::path::Path>,
    n_past_actions: usize,
    temperature: f32,
) -> Result<Box<dyn Policy>, crate::learning::model::ModelError> {
    use crate::learning::model::{ModelKind, Net};
    Ok(match checkpoint {
        None => Box::new(OraclePolicy::bin_picker()),
        Some(path) => {
            let (net, _) = Net::load(ModelKind::Affordance, path, &candle_core::Device::Cpu)?;
            Box::new(
                crate::policy::LearnedPolicy::new(
                    net,
                    "self-supervised",
                    n_past_actions,
                    Some(path.to_path_buf()),
                )
                .with_failure_memory()
                .with_exploration(temperature),
            )
        }
    })
}

impl std::fmt::Display for CollectReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "{} bins, {} attempts, {} new labels ({} lifted another object than aimed at), {} base labels",
            self.scenes, self.attempts, self.labels_added, self.wrong_object, self.base_labels
        )?;
        for (name, n) in &self.added_by_object {
            writeln!(f, "  {name:<18} +{n}")?;
        }
        let failed: usize = self.failures_by_reason.values().sum();
        writeln!(
            f,
            "{failed} failed grasps kept in failures.json ({} from the base)",
            self.base_failures
        )?;
        for (reason, n) in &self.failures_by_reason {
            writeln!(f, "  {reason:<18} +{n}")?;
        }
        let left: usize = self.left_per_scene.iter().sum();
        write!(
            f,
            "objects left in tote 1 after the bins: {left} of {}",
            self.objects_dropped
        )
    }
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
