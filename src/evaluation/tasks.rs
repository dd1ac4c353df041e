//! The homework evaluations: `pick_training` / `pick_testing` (each object alone, 3 attempts, seeds
//! `n*100 + i + 10000`) and `empty_bin` (all 15 objects, 25 attempts, place on success), with one PNG
//! per attempt and a `results.json` report, written atomically at the end.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

use serde::Serialize;

use crate::evaluation::attempt::{
    Attempt, AttemptError, AttemptSpec, BinObserver, BinSpec, run_attempt, run_bin,
};
pub use crate::evaluation::attempt::{AttemptRecord, AttemptTimings};
use crate::evaluation::protocol;
use crate::geometry::camera::Camera;
use crate::geometry::observation::Observation;
use crate::policy::Policy;
use crate::render::{RenderError, Renderer};
use crate::sim::{Sim, SimError};
use crate::util::fs::file_hash;
use crate::util::fs::write_atomic;
use crate::util::stats::{Interval, wilson_interval};

/// Which evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
#[value(rename_all = "snake_case")]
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

    /// The objects the task uses: the set's training split, its test split, or every object.
    pub fn objects(self, set: &crate::scene::ObjectSet) -> crate::scene::SceneResult<Vec<String>> {
        use crate::scene::object_set::Split;
        match self {
            Self::PickTraining => set.names_in(Split::Train),
            Self::PickTesting => set.names_in(Split::Test),
            Self::EmptyBin => Ok(set.names.clone()),
        }
    }

    /// The homework's folder of per-attempt visualisations.
    pub fn vis_dir_name(self) -> String {
        format!("eval_{}_vis", self.name())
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
    /// Failure suppression the policy was built with (the learned policy applies it; recorded here).
    pub n_past_actions: usize,
    /// Where `eval_<task>_vis/` goes.
    pub out_dir: PathBuf,
    /// Recorded in the report.
    pub checkpoint: Option<PathBuf>,
    pub command_line: String,
}

#[derive(Debug, Clone, Default, Serialize)]
pub struct ObjectResult {
    pub attempts: usize,
    pub successes: usize,
    pub success_rate: f64,
    /// Wilson 95 % interval of the success rate.
    pub success_rate_ci95: Interval,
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
    /// Wilson 95 % interval of the success rate.
    pub success_rate_ci95: Interval,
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
    #[error(transparent)]
    Attempt(#[from] AttemptError),
    #[error(transparent)]
    Fs(#[from] crate::util::fs::FsError),
    #[error("no objects to evaluate on")]
    NoObjects,
    #[error("{what} is 0: there would be no attempt to evaluate")]
    NoAttempts { what: &'static str },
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

/// An [`EvalObserver`] hearing a bin.
struct EvalBinObserver<'a>(&'a mut dyn EvalObserver);

impl BinObserver<EvalError> for EvalBinObserver<'_> {
    fn attempt(&mut self, attempt: &Attempt, sim: &Sim) -> Result<(), EvalError> {
        self.0.attempt(&attempt.record, sim);
        Ok(())
    }
    fn step(&mut self, sim: &Sim) {
        self.0.step(sim)
    }
}

/// Runs an evaluation; `observer` hears about every attempt as it finishes (and, if it wants, every
/// physics step).
pub fn run_eval(
    sim: &mut Sim,
    renderer: &mut Renderer,
    policy: &mut dyn Policy,
    config: &EvalConfig,
    observer: &mut dyn EvalObserver,
) -> Result<EvalReport, EvalError> {
    if config.objects.is_empty() {
        return Err(EvalError::NoObjects);
    }
    match config.task {
        EvalTask::EmptyBin if config.empty_bin_attempts == 0 => {
            return Err(EvalError::NoAttempts { what: "attempts" });
        }
        EvalTask::PickTraining | EvalTask::PickTesting if config.attempts_per_object == 0 => {
            return Err(EvalError::NoAttempts {
                what: "attempts per object",
            });
        }
        _ => {}
    }
    let start = Instant::now();
    let vis_dir = config.out_dir.join(config.task.vis_dir_name());
    let results_path = vis_dir.join("results.json");
    crate::util::fs::create_dir_all(&vis_dir)?;
    // A report from an earlier run must not pass for this one's if this one fails.
    let _ = std::fs::remove_file(&results_path);
    let camera = Camera::homework_top_down();
    let mut attempts = Vec::new();
    let (mut counts, mut names) = (None, None);
    match config.task {
        EvalTask::PickTraining | EvalTask::PickTesting => {
            for (n, name) in config.objects.iter().enumerate() {
                for i in 0..config.attempts_per_object {
                    let seed = protocol::pick_seed(n, i);
                    sim.reset(seed, std::slice::from_ref(name))?;
                    let vis = vis_dir.join(format!("{name}_{i}.png"));
                    let spec = AttemptSpec {
                        index: attempts.len(),
                        target_object: Some(name.clone()),
                        scene_seed: seed,
                        place: false,
                        visualisation: Some(&vis),
                    };
                    let attempt =
                        run_attempt(sim, renderer, &camera, policy, &[], &spec, &mut |s| {
                            observer.step(s)
                        })?;
                    // A policy that sees nothing to pick on a one-object scene has failed it.
                    let record = match attempt {
                        Some(a) => a.record,
                        None => no_pick_record(&spec),
                    };
                    observer.attempt(&record, sim);
                    attempts.push(record);
                }
            }
        }
        EvalTask::EmptyBin => {
            let bin = BinSpec {
                seed: config.seed,
                objects: &config.objects,
                attempts: config.empty_bin_attempts,
                visualisation_dir: Some(&vis_dir),
            };
            attempts = run_bin(
                sim,
                renderer,
                &camera,
                policy,
                &bin,
                &mut EvalBinObserver(observer),
            )?;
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
        r.success_rate_ci95 = wilson_interval(r.successes, r.attempts);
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
        success_rate_ci95: wilson_interval(successes, attempts.len()),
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
    write_atomic(&results_path, json.as_bytes())?;
    Ok(report)
}

/// The record of an attempt in which the policy chose nothing (a failure with reason `no_pick`).
fn no_pick_record(spec: &AttemptSpec) -> AttemptRecord {
    AttemptRecord {
        index: spec.index,
        target_object: spec.target_object.clone(),
        scene_seed: spec.scene_seed,
        image_grasp: crate::geometry::grasp::ImageGrasp::new(0.0, 0.0, 0.0),
        world_grasp: None,
        affordance: None,
        success: false,
        aimed_at: None,
        aimed_mask: None,
        object: None,
        failure_reason: Some(crate::sim::outcome::FailureReason::NoPick),
        placed_in_tote_2: None,
        skipped_picks: 0,
        cleared_depth: None,
        visualisation: String::new(),
        timings: AttemptTimings::default(),
    }
}

/// The name of the object whose mask in `obs` covers the grasp's (rounded) pixel, if any.
pub fn aimed_object(
    obs: &Observation,
    sim: &Sim,
    grasp: &crate::geometry::grasp::ImageGrasp,
) -> Option<String> {
    let id = crate::evaluation::attempt::mask_under(obs, grasp)?;
    sim.object_name_for_mask(id).map(str::to_string)
}

impl EvalReport {
    /// The summary table printed after a run.
    pub fn summary(&self) -> String {
        let mut s = format!(
            "{} with {} ({} attempts)\n{:<22} {:>8} {:>9} {:>7}  {}\n",
            self.task.name(),
            self.model,
            self.attempts.len(),
            "object",
            "attempts",
            "successes",
            "rate",
            "95 % interval (Wilson)"
        );
        for (name, r) in &self.per_object {
            s += &format!(
                "{name:<22} {:>8} {:>9} {:>6.0}%  {}\n",
                r.attempts,
                r.successes,
                100.0 * r.success_rate,
                r.success_rate_ci95.percent()
            );
        }
        s += &format!(
            "{:<22} {:>8} {:>9} {:>6.1}%  {}\n",
            "all",
            self.attempts.len(),
            self.successes,
            100.0 * self.success_rate,
            self.success_rate_ci95.percent()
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
