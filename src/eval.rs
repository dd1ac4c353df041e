//! The homework evaluations: `pick_training` / `pick_testing` (each object alone, 3 attempts, seeds
//! `n*100 + i + 10000`) and `empty_bin` (all 15 objects, 25 attempts, place on success), with one PNG
//! per attempt and a `results.json` report, written atomically at the end.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use image::RgbImage;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::camera::Camera;
pub use crate::dataset::labels::file_hash;
use crate::dataset::labels::{save_png_atomic, write_atomic};
use crate::grasp::{ImageGrasp, ROTATION_BINS, WorldGrasp, bin_angle_deg};
use crate::model::Net;
use crate::model::predict::{Prediction, action_visualisation, predict};
use crate::observation::Observation;
use crate::render::{RenderError, Renderer};
use crate::sim::task::Task;
use crate::sim::{Sim, SimError};

/// Which evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EvalTask {
    PickTraining,
    PickTesting,
    EmptyBin,
}

impl EvalTask {
    pub fn name(self) -> &'static str {
        match self {
            Self::PickTraining => "pick_training",
            Self::PickTesting => "pick_testing",
            Self::EmptyBin => "empty_bin",
        }
    }

    /// The homework's folder of per-attempt visualisations.
    pub fn vis_dir_name(self) -> String {
        format!("eval_{}_vis", self.name())
    }
}

impl std::str::FromStr for EvalTask {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "pick_training" => Ok(Self::PickTraining),
            "pick_testing" => Ok(Self::PickTesting),
            "empty_bin" => Ok(Self::EmptyBin),
            other => Err(format!(
                "unknown task '{other}' (expected pick_training, pick_testing or empty_bin)"
            )),
        }
    }
}

/// The homework's default empty-bin seed.
pub const EMPTY_BIN_SEED: u64 = 10_000_000;
/// Attempts per object in the pick tasks.
pub const PICK_ATTEMPTS_PER_OBJECT: usize = 3;
/// Attempts in empty_bin.
pub const EMPTY_BIN_ATTEMPTS: usize = 25;
/// At most this many unreachable picks are passed over in one attempt (then the last one is tried).
pub const MAX_SKIPPED_PICKS: usize = 16;

/// Who chooses the grasps.
pub enum Policy {
    Model(Net),
    /// Uniformly random pixels over the tote floor (rows 28-100, columns 18-110) and a random bin:
    /// the baseline a learned model has to beat.
    Random(ChaCha8Rng),
}

impl Policy {
    pub fn name(&self) -> &'static str {
        match self {
            Self::Model(net) => net.kind().name(),
            Self::Random(_) => "random",
        }
    }
}

#[derive(Debug, Clone)]
pub struct EvalConfig {
    pub task: EvalTask,
    /// Objects of the pick tasks, in homework order (object `n` uses seeds `n*100 + i + 10000`), or
    /// every object of empty_bin.
    pub objects: Vec<String>,
    /// empty_bin's seed.
    pub seed: u64,
    pub attempts_per_object: usize,
    pub empty_bin_attempts: usize,
    /// Failure suppression: the last K attempts are suppressed in the affordance maps.
    pub n_past_actions: usize,
    /// Where `eval_<task>_vis/` goes.
    pub out_dir: PathBuf,
    /// Recorded in the report.
    pub checkpoint: Option<PathBuf>,
    pub command_line: String,
}

/// One attempt of an evaluation.
#[derive(Debug, Clone, Serialize)]
pub struct AttemptRecord {
    pub index: usize,
    /// The object the scene was made for (pick tasks) or none (empty_bin).
    pub target_object: Option<String>,
    pub scene_seed: u64,
    pub image_grasp: ImageGrasp,
    pub world_grasp: Option<WorldGrasp>,
    pub affordance: Option<f32>,
    pub success: bool,
    /// The object under the grasp's pixel in the camera's mask (none: background or tote), so a
    /// failed attempt says what it was aimed at.
    pub aimed_at: Option<String>,
    /// The object held at home.
    pub object: Option<String>,
    /// missed, slipped, unreachable, collision, or invalid_pixel (no depth / outside the image).
    pub failure_reason: Option<String>,
    /// empty_bin: whether the held object landed in tote 2.
    pub placed_in_tote_2: Option<bool>,
    /// Better-scored picks the affordance policy passed over first because the arm could not reach
    /// them (or their pixel had no depth).
    pub skipped_picks: usize,
    pub visualisation: String,
    pub timings: AttemptTimings,
}

#[derive(Debug, Clone, Default, Serialize)]
pub struct AttemptTimings {
    pub predict_s: f64,
    pub grasp_s: f64,
    pub place_s: f64,
}

#[derive(Debug, Clone, Default, Serialize)]
pub struct ObjectResult {
    pub attempts: usize,
    pub successes: usize,
    pub success_rate: f64,
}

/// `results.json`.
#[derive(Debug, Clone, Serialize)]
pub struct EvalReport {
    pub task: EvalTask,
    pub model: String,
    pub checkpoint: Option<PathBuf>,
    /// FNV-1a 64 of the checkpoint file.
    pub checkpoint_hash: Option<String>,
    pub seed: u64,
    pub n_past_actions: usize,
    pub command_line: String,
    pub attempts: Vec<AttemptRecord>,
    /// Pick tasks: by the scene's object. empty_bin: a success counts for the object lifted, a
    /// failure for the object it was aimed at (attempts at the background are left out).
    pub per_object: BTreeMap<String, ObjectResult>,
    pub successes: usize,
    pub success_rate: f64,
    /// empty_bin: objects still in tote 1, in tote 2, and elsewhere (fallen out) at the end.
    pub objects_left: Option<usize>,
    pub objects_moved: Option<usize>,
    pub objects_lost: Option<usize>,
    /// empty_bin: which objects were left in tote 1, and which ended outside both totes.
    pub left_in_tote_1: Option<Vec<String>>,
    pub lost_objects: Option<Vec<String>>,
    pub wall_s: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum EvalError {
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error("the model failed on attempt {attempt}: {source}")]
    Model {
        attempt: usize,
        source: candle_core::Error,
    },
    #[error("cannot write {path}: {message}")]
    Write { path: PathBuf, message: String },
    #[error("no objects to evaluate on")]
    NoObjects,
}

/// What a caller hears while an evaluation runs.
pub trait EvalObserver {
    /// After every attempt, with the simulator as the attempt left it.
    fn attempt(&mut self, record: &AttemptRecord, sim: &Sim);

    /// After every physics step of a grasp or a place (the GUI streams the moving scene from here).
    fn step(&mut self, _sim: &Sim) {}
}

/// A closure hears only the finished attempts.
impl<F: FnMut(&AttemptRecord, &Sim)> EvalObserver for F {
    fn attempt(&mut self, record: &AttemptRecord, sim: &Sim) {
        self(record, sim)
    }
}

/// Runs an evaluation; `observer` hears about every attempt as it finishes (and, if it wants, every
/// physics step).
pub fn run_eval(
    sim: &mut Sim,
    renderer: &mut Renderer,
    policy: &mut Policy,
    config: &EvalConfig,
    observer: &mut dyn EvalObserver,
) -> Result<EvalReport, EvalError> {
    if config.objects.is_empty() {
        return Err(EvalError::NoObjects);
    }
    let start = Instant::now();
    let vis_dir = config.out_dir.join(config.task.vis_dir_name());
    let results_path = vis_dir.join("results.json");
    let write_err = |path: &Path, e: &dyn std::fmt::Display| EvalError::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    std::fs::create_dir_all(&vis_dir).map_err(|e| write_err(&vis_dir, &e))?;
    // A report from an earlier run must not pass for this one's if this one fails.
    let _ = std::fs::remove_file(&results_path);
    let camera = Camera::homework_top_down();
    let mut attempts = Vec::new();
    let (mut counts, mut names) = (None, None);
    match config.task {
        EvalTask::PickTraining | EvalTask::PickTesting => {
            for (n, name) in config.objects.iter().enumerate() {
                for i in 0..config.attempts_per_object {
                    let seed = (n * 100 + i + 10_000) as u64;
                    sim.reset(seed, std::slice::from_ref(name))?;
                    let record = attempt(
                        sim,
                        renderer,
                        &camera,
                        policy,
                        &[],
                        attempts.len(),
                        Some(name.clone()),
                        seed,
                        false,
                        &vis_dir.join(format!("{name}_{i}.png")),
                        observer,
                    )?;
                    observer.attempt(&record, sim);
                    attempts.push(record);
                }
            }
        }
        EvalTask::EmptyBin => {
            sim.reset(config.seed, &config.objects)?;
            let mut past: Vec<ImageGrasp> = Vec::new();
            for i in 0..config.empty_bin_attempts {
                if sim.counts().in_tote_1 == 0 {
                    break;
                }
                let recent = &past[past.len().saturating_sub(config.n_past_actions)..];
                let record = attempt(
                    sim,
                    renderer,
                    &camera,
                    policy,
                    recent,
                    i,
                    None,
                    config.seed,
                    true,
                    &vis_dir.join(format!("{i}.png")),
                    observer,
                )?;
                past.push(record.image_grasp);
                observer.attempt(&record, sim);
                attempts.push(record);
            }
            counts = Some(sim.counts());
            names = Some(sim.names_left_and_lost());
        }
    }
    let (left_in_tote_1, lost_objects) = names.unzip();
    let mut per_object: BTreeMap<String, ObjectResult> = BTreeMap::new();
    for a in &attempts {
        if let Some(key) = a.counted_object() {
            let r = per_object.entry(key.to_string()).or_default();
            r.attempts += 1;
            r.successes += a.success as usize;
        }
    }
    for r in per_object.values_mut() {
        r.success_rate = r.successes as f64 / r.attempts.max(1) as f64;
    }
    let successes = attempts.iter().filter(|a| a.success).count();
    let report = EvalReport {
        task: config.task,
        model: policy.name().to_string(),
        checkpoint: config.checkpoint.clone(),
        checkpoint_hash: config.checkpoint.as_deref().and_then(file_hash),
        seed: config.seed,
        n_past_actions: config.n_past_actions,
        command_line: config.command_line.clone(),
        success_rate: successes as f64 / attempts.len().max(1) as f64,
        successes,
        attempts,
        per_object,
        objects_left: counts.map(|c| c.in_tote_1),
        objects_moved: counts.map(|c| c.in_tote_2),
        objects_lost: counts.map(|c| c.elsewhere),
        left_in_tote_1,
        lost_objects,
        wall_s: start.elapsed().as_secs_f64(),
    };
    let json = serde_json::to_string_pretty(&report).expect("report serialises");
    write_atomic(&results_path, json.as_bytes()).map_err(|e| write_err(&results_path, &e))?;
    Ok(report)
}

#[allow(clippy::too_many_arguments)]
fn attempt(
    sim: &mut Sim,
    renderer: &mut Renderer,
    camera: &Camera,
    policy: &mut Policy,
    past: &[ImageGrasp],
    index: usize,
    target_object: Option<String>,
    scene_seed: u64,
    place: bool,
    vis_path: &Path,
    observer: &mut dyn EvalObserver,
) -> Result<AttemptRecord, EvalError> {
    let obs = renderer.observe(&sim.snapshot(false), camera)?;
    let rgb = obs.rgb_image();
    let t = Instant::now();
    let mut choice = choose(policy, &rgb, past).map_err(|source| EvalError::Model {
        attempt: index,
        source,
    })?;
    // Like any bin picker, the affordance policy passes over picks the arm cannot reach (or that
    // have no depth), taking the next best: otherwise a static scene repeats the same dead pick.
    let skipped_picks = pass_over_unexecutable(&mut choice, &obs, camera, sim, past);
    let Prediction {
        grasp,
        affordance,
        visualisation: vis,
        ..
    } = choice;
    let predict_s = t.elapsed().as_secs_f64();
    save_png_atomic(vis_path, &vis).map_err(|e| EvalError::Write {
        path: vis_path.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut record = AttemptRecord {
        index,
        target_object,
        scene_seed,
        image_grasp: grasp,
        world_grasp: None,
        affordance,
        success: false,
        aimed_at: aimed_object(&obs, sim, &grasp),
        object: None,
        failure_reason: None,
        placed_in_tote_2: None,
        skipped_picks,
        visualisation: vis_path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
        timings: AttemptTimings {
            predict_s,
            ..Default::default()
        },
    };
    let world = match obs.world_grasp(camera, &grasp) {
        Ok(w) => w,
        Err(e) => {
            tracing::warn!(attempt = index, error = %e, "predicted grasp has no usable pixel");
            record.failure_reason = Some("invalid_pixel".into());
            return Ok(record);
        }
    };
    record.world_grasp = Some(world);
    let t = Instant::now();
    let outcome = sim.execute_grasp_observed(&world, &mut |sim: &Sim| observer.step(sim));
    record.timings.grasp_s = t.elapsed().as_secs_f64();
    record.success = outcome.success;
    record.object = outcome.object.clone();
    record.failure_reason = outcome.reason.map(|r| r.name().to_string());
    if place && outcome.success {
        let t = Instant::now();
        record.placed_in_tote_2 = Some(
            sim.execute_place_observed(&mut |sim: &Sim| observer.step(sim))
                .in_tote_2,
        );
        record.timings.place_s = t.elapsed().as_secs_f64();
    }
    Ok(record)
}

/// The name of the object whose mask in `obs` covers the grasp's (rounded) pixel, if any.
pub fn aimed_object(obs: &Observation, sim: &Sim, grasp: &ImageGrasp) -> Option<String> {
    let id = obs
        .mask_at(grasp.x.round() as i64, grasp.y.round() as i64)
        .ok()?;
    sim.object_name_for_mask(id).map(str::to_string)
}

/// Moves an affordance `prediction` past picks the arm cannot make from `sim`'s state (no joint
/// solution on the way, or no depth at the pixel), taking the next best each time (at most
/// [`MAX_SKIPPED_PICKS`]) and keeping its grasp, score and visualisation in step; returns how many
/// it passed over (always 0 for predictions without heat maps).
pub fn pass_over_unexecutable(
    prediction: &mut Prediction,
    obs: &Observation,
    camera: &Camera,
    sim: &Sim,
    past: &[ImageGrasp],
) -> usize {
    let Some(maps) = prediction.heatmaps.as_mut() else {
        return 0;
    };
    let rejected = maps.pick_executable(past, MAX_SKIPPED_PICKS, |g| {
        obs.world_grasp(camera, g)
            .is_ok_and(|w| Task::grasp(sim, &w).is_ok())
    });
    if !rejected.is_empty() {
        tracing::debug!(?rejected, "passed over picks the arm cannot make");
        prediction.grasp = maps.grasp;
        prediction.affordance = Some(maps.affordance);
        prediction.visualisation = maps.visualisation();
    }
    rejected.len()
}

fn choose(
    policy: &mut Policy,
    rgb: &RgbImage,
    past: &[ImageGrasp],
) -> candle_core::Result<Prediction> {
    match policy {
        Policy::Model(net) => predict(net, rgb, past),
        Policy::Random(rng) => {
            let grasp = ImageGrasp::new(
                rng.random_range(18..=110) as f64,
                rng.random_range(28..=100) as f64,
                bin_angle_deg(rng.random_range(0..ROTATION_BINS)),
            );
            Ok(Prediction {
                grasp,
                affordance: None,
                visualisation: action_visualisation(rgb, &grasp, None),
                heatmaps: None,
            })
        }
    }
}

/// A random-grasp policy with its own seeded stream.
pub fn random_policy(seed: u64) -> Policy {
    Policy::Random(ChaCha8Rng::seed_from_u64(seed))
}

impl AttemptRecord {
    /// The object this attempt counts for: the scene's object (pick tasks); in empty_bin, which has
    /// no target, the object lifted on a success and the object aimed at on a failure.
    pub fn counted_object(&self) -> Option<&str> {
        (self.target_object.as_deref())
            .or(self.object.as_deref().filter(|_| self.success))
            .or(self.aimed_at.as_deref())
    }

    /// One line: index, object, image grasp, outcome and reason.
    pub fn summary_line(&self) -> String {
        format!(
            "{:2} {:<18} ({:5.1}, {:5.1}, {:5.1} deg) {}{}{}",
            self.index,
            self.counted_object().unwrap_or("-"),
            self.image_grasp.x,
            self.image_grasp.y,
            self.image_grasp.angle_deg,
            if self.success { "success" } else { "fail" },
            self.failure_reason
                .as_deref()
                .map(|r| format!(" ({r})"))
                .unwrap_or_default(),
            if self.skipped_picks > 0 {
                format!(
                    " [passed over {} unreachable pick(s) first]",
                    self.skipped_picks
                )
            } else {
                String::new()
            }
        )
    }
}

impl EvalReport {
    /// The summary table printed after a run.
    pub fn summary(&self) -> String {
        let mut s = format!(
            "{} with {} ({} attempts)\n{:<22} {:>8} {:>9} {:>7}\n",
            self.task.name(),
            self.model,
            self.attempts.len(),
            "object",
            "attempts",
            "successes",
            "rate"
        );
        for (name, r) in &self.per_object {
            s += &format!(
                "{name:<22} {:>8} {:>9} {:>6.0}%\n",
                r.attempts,
                r.successes,
                100.0 * r.success_rate
            );
        }
        s += &format!(
            "{:<22} {:>8} {:>9} {:>6.1}%\n",
            "all",
            self.attempts.len(),
            self.successes,
            100.0 * self.success_rate
        );
        if let (Some(l), Some(m), Some(o)) =
            (self.objects_left, self.objects_moved, self.objects_lost)
        {
            s += &format!("objects left in tote 1: {l}, moved to tote 2: {m}, lost: {o}\n");
            for (what, names) in [("left", &self.left_in_tote_1), ("lost", &self.lost_objects)] {
                if let Some(names) = names.as_ref().filter(|n| !n.is_empty()) {
                    s += &format!("  {what}: {}\n", names.join(", "));
                }
            }
        }
        s += &format!("wall time {:.1} s", self.wall_s);
        s
    }
}
