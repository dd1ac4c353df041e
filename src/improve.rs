//! The self-supervised recipe in one resumable command: oracle labels in cluttered bins, then rounds
//! of the network trying grasps itself (each attempt a sample: a lift a label, a failure a
//! negative) and training on everything so far, every round's model benchmarked on validation bins
//! and the best one kept.
//!
//! Each round's stages (collect, train, validate) record what they measured in
//! `round<k>/round.json` as they finish; a rerun with the same folder skips what is recorded and
//! redoes a stage that was cut off. The ten test objects never enter a bin of the collection.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::bench::clutter::{self, ClutterConfig, ClutterError, VALIDATION_FIRST_SEED};
use crate::labeling::collect::{self, CollectConfig, CollectError};
use crate::learning::model::input::ModelInput;
use crate::learning::model::{ModelError, ModelKind};
use crate::learning::train::{TrainConfig, TrainError, train};
use crate::policy::PolicySpec;
use crate::render::{RenderDevice, Renderer};
use crate::scene::{ObjectSet, SceneError};
use crate::sim::{Sim, SimError};
use crate::util::fs::FsError;

/// Collection bins of round k of training seed s start at `COLLECT_FIRST_SEED + s *
/// SEED_STRIDE + k * ROUND_STRIDE`: apart from the labeling seeds and below the validation (40M)
/// and evaluation (50M) bins.
pub const COLLECT_FIRST_SEED: u64 = 31_000_000;
const SEED_STRIDE: u64 = 100_000;
const ROUND_STRIDE: u64 = 10_000;
/// Training seeds above this would run the collection into the validation bins.
pub const MAX_SEED: u64 = 89;
/// Bins a round may collect, so its seeds stay inside its stride.
pub const MAX_BINS_PER_ROUND: usize = ROUND_STRIDE as usize;

/// The procedural objects' seed (the same set for every training seed).
const OBJECTS_SEED: u64 = 0;

/// The homework's loss weight, for runs recorded before [`ImproveConfig::other_objects_weight`].
fn full_weight() -> f32 {
    1.0
}

/// The record of a round, in its folder.
pub const ROUND_FILE: &str = "round.json";
/// The report, in the output folder.
pub const REPORT_FILE: &str = "improve.md";
/// The chosen weights and their sidecar, in the output folder.
pub const BEST_CHECKPOINT: &str = "best.safetensors";

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ImproveConfig {
    pub out_dir: PathBuf,
    /// Training seed; it also shifts the collection bins, so each seed sees its own data.
    pub seed: u64,
    pub input: ModelInput,
    /// The affordance network with its extra level ([`crate::learning::model::mini_unet::MiniUNet::is_deep`]).
    #[serde(default)]
    pub deep: bool,
    /// Loss weight of the other objects' pixels in a label's example
    /// ([`crate::learning::train::TrainConfig::other_objects_weight`]; 1: the homework's).
    #[serde(default = "full_weight")]
    pub other_objects_weight: f32,
    /// Self-supervised rounds after the oracle's round 0.
    pub rounds: usize,
    /// Bins the oracle empties for round 0.
    pub oracle_bins: usize,
    /// Bins the network empties in each later round.
    pub bins_per_round: usize,
    /// Attempts per collection bin.
    pub attempts_per_bin: usize,
    /// Procedural objects written into the collection's object set.
    pub procedural_objects: usize,
    /// Procedural objects too wide for the jaw every way, written after the others.
    #[serde(default)]
    pub unfit_objects: usize,
    /// Procedural objects added to each collection bin, beside the five training objects.
    pub extras_per_scene: usize,
    /// Epochs of round 0 (from scratch).
    pub first_epochs: usize,
    /// Epochs of each later round (from the previous round's weights, on all data so far).
    pub round_epochs: usize,
    /// Adam's starting learning rate in the later rounds (round 0 keeps the homework's 1e-3): a
    /// smaller step fine-tunes the previous weights instead of moving them as far as from scratch.
    #[serde(default = "homework_learning_rate")]
    pub round_learning_rate: f64,
    /// Exploration temperature of the network's own trials (0: its argmax).
    pub temperature: f32,
    /// Failure suppression of the network's trials (the last K attempts of the bin).
    pub n_past_actions: usize,
    /// Validation bins (from seed 40000000) each round's model empties.
    pub validation_bins: usize,
    /// Worker threads of the validation bins.
    pub jobs: usize,
    pub physics: crate::sim::PhysicsParams,
}

#[derive(Debug, thiserror::Error)]
pub enum ImproveError {
    #[error(
        "the folder {dir} holds a run with other settings (its improve.json differs in more than \
         --rounds and --jobs); use a new --out, or the same options as before to resume it"
    )]
    OtherRun { dir: PathBuf },
    #[error("{what}: {value} is out of range ({range})")]
    BadSetting {
        what: &'static str,
        value: u64,
        range: &'static str,
    },
    #[error("cannot read {path}: {message}")]
    Record { path: PathBuf, message: String },
    #[error("stopped during round {round} (rerun the same command to resume)")]
    Stopped { round: usize },
    #[error("training round {round} saved no checkpoint in {dir}")]
    NoCheckpoint { round: usize, dir: PathBuf },
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error(transparent)]
    Collect(#[from] CollectError),
    #[error(transparent)]
    Train(#[from] TrainError),
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    Clutter(#[from] ClutterError),
    #[error(transparent)]
    Fs(#[from] FsError),
}

/// What a round's collection gathered (the labels folder holds everything so far).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct CollectRecord {
    pub bins: usize,
    pub attempts: usize,
    pub labels_added: usize,
    pub failures_added: usize,
    pub labels_total: usize,
    pub failures_total: usize,
    pub wall_s: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct TrainRecord {
    pub epochs: usize,
    pub best_test_loss: f64,
    pub wall_s: f64,
}

/// The round's model on the validation bins.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ValidationRecord {
    pub bins: usize,
    pub left_mean: f64,
    pub left_se: f64,
    pub worst: usize,
    pub gsr: f64,
    pub lost_mean: f64,
    pub transport: f64,
    pub wall_s: f64,
}

#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct RoundRecord {
    pub round: usize,
    pub collect: Option<CollectRecord>,
    pub train: Option<TrainRecord>,
    pub validation: Option<ValidationRecord>,
}

/// What the whole run did.
#[derive(Debug, Clone)]
pub struct ImproveReport {
    pub rounds: Vec<RoundRecord>,
    /// The round whose model the validation bins chose.
    pub chosen: usize,
    pub best_checkpoint: PathBuf,
    pub report_path: PathBuf,
}

impl ImproveConfig {
    fn check(&self) -> Result<(), ImproveError> {
        let bad = |what, value: usize, range| ImproveError::BadSetting {
            what,
            value: value as u64,
            range,
        };
        if self.seed > MAX_SEED {
            return Err(ImproveError::BadSetting {
                what: "--seed",
                value: self.seed,
                range: "0 to 89",
            });
        }
        for (what, value) in [
            ("--oracle-bins", self.oracle_bins),
            ("--bins-per-round", self.bins_per_round),
        ] {
            if value == 0 || value > MAX_BINS_PER_ROUND {
                return Err(bad(what, value, "1 to 10000"));
            }
        }
        for (what, value) in [
            ("--attempts", self.attempts_per_bin),
            ("--first-epochs", self.first_epochs),
            ("--round-epochs", self.round_epochs),
            ("--validation-bins", self.validation_bins),
        ] {
            if value == 0 {
                return Err(bad(what, value, "at least 1"));
            }
        }
        Ok(())
    }

    fn round_dir(&self, round: usize) -> PathBuf {
        self.out_dir.join(format!("round{round}"))
    }

    fn objects_dir(&self) -> PathBuf {
        self.out_dir.join("objects")
    }

    fn collect_first_seed(&self, round: usize) -> u64 {
        COLLECT_FIRST_SEED + self.seed * SEED_STRIDE + round as u64 * ROUND_STRIDE
    }
}

/// The homework's Adam rate, which runs recorded before the later rounds had their own rate used.
fn homework_learning_rate() -> f64 {
    TrainConfig::homework(ModelKind::Affordance, PathBuf::new(), PathBuf::new()).learning_rate
}

/// The checkpoint round `round` trained, under `out_dir`.
pub fn round_checkpoint(out_dir: &Path, round: usize) -> PathBuf {
    out_dir
        .join(format!("round{round}"))
        .join("model")
        .join(BEST_CHECKPOINT)
}

/// Runs (or resumes) the recipe: `shipped` is the shipped object set (the validation bins), the
/// workcell under `assets`; `say` gets a line per step; `stop` ends it after the running epoch or
/// bin (a rerun resumes).
pub fn run_improve(
    config: &ImproveConfig,
    assets: &Path,
    shipped: &ObjectSet,
    device: &RenderDevice,
    say: &(dyn Fn(&str) + Sync),
    stop: &Arc<AtomicBool>,
) -> Result<ImproveReport, ImproveError> {
    config.check()?;
    crate::util::fs::create_dir_all(&config.out_dir)?;
    check_same_run(config)?;
    let objects_dir = config.objects_dir();
    if !objects_dir.join(OBJECTS_DONE).exists() {
        let unfit = match config.unfit_objects {
            0 => String::new(),
            n => format!(" ({n} too wide for the jaw)"),
        };
        say(&format!(
            "writing {} procedural objects{unfit} to {}",
            config.procedural_objects + config.unfit_objects,
            objects_dir.display()
        ));
        remove_dir_if_present(&objects_dir)?;
        crate::scene::procedural::write_object_set(
            shipped,
            &objects_dir,
            crate::scene::procedural::ProceduralCounts {
                fitting: config.procedural_objects,
                unfit: config.unfit_objects,
            },
            OBJECTS_SEED,
            false,
        )?;
        crate::util::fs::write_atomic(&objects_dir.join(OBJECTS_DONE), b"done\n")?;
    }
    let set = ObjectSet::open(&objects_dir)?;
    let mut rounds = Vec::new();
    for round in 0..=config.rounds {
        let record = run_round(config, assets, shipped, &set, device, round, say, stop)?;
        rounds.push(record);
    }
    let chosen = choose(&rounds);
    let best = round_checkpoint(&config.out_dir, chosen);
    let best_checkpoint = config.out_dir.join(BEST_CHECKPOINT);
    copy_atomic(&best, &best_checkpoint)?;
    copy_atomic(
        &best.with_extension("json"),
        &best_checkpoint.with_extension("json"),
    )?;
    let report_path = config.out_dir.join(REPORT_FILE);
    crate::util::fs::write_atomic(
        &report_path,
        report_markdown(config, &rounds, chosen).as_bytes(),
    )?;
    say(&format!(
        "the validation bins chose round {chosen}: {}",
        best_checkpoint.display()
    ));
    Ok(ImproveReport {
        rounds,
        chosen,
        best_checkpoint,
        report_path,
    })
}

const OBJECTS_DONE: &str = "objects.done";
const CONFIG_FILE: &str = "improve.json";

/// A folder holds one run: resuming with other settings would mix two recipes.
fn check_same_run(config: &ImproveConfig) -> Result<(), ImproveError> {
    let path = config.out_dir.join(CONFIG_FILE);
    let text = serde_json::to_string_pretty(config).map_err(|e| ImproveError::Record {
        path: path.clone(),
        message: e.to_string(),
    })?;
    match std::fs::read_to_string(&path) {
        Ok(old) => {
            // More rounds extend a run, and the worker count changes no result.
            let comparable = |c: &ImproveConfig| ImproveConfig {
                rounds: 0,
                jobs: 0,
                ..c.clone()
            };
            let same = serde_json::from_str::<ImproveConfig>(&old)
                .is_ok_and(|o| comparable(&o) == comparable(config));
            if !same {
                return Err(ImproveError::OtherRun {
                    dir: config.out_dir.clone(),
                });
            }
            Ok(())
        }
        Err(_) => Ok(crate::util::fs::write_atomic(&path, text.as_bytes())?),
    }
}

#[allow(clippy::too_many_arguments)]
fn run_round(
    config: &ImproveConfig,
    assets: &Path,
    shipped: &ObjectSet,
    set: &ObjectSet,
    device: &RenderDevice,
    round: usize,
    say: &(dyn Fn(&str) + Sync),
    stop: &Arc<AtomicBool>,
) -> Result<RoundRecord, ImproveError> {
    let dir = config.round_dir(round);
    crate::util::fs::create_dir_all(&dir)?;
    let record_path = dir.join(ROUND_FILE);
    let mut record = read_record(&record_path)?.unwrap_or(RoundRecord {
        round,
        ..RoundRecord::default()
    });
    let stopped = || {
        stop.load(std::sync::atomic::Ordering::Relaxed)
            .then_some(ImproveError::Stopped { round })
    };
    // Ctrl-C is honoured between stages too (a collection or a validation runs to its end).
    if let Some(e) = stopped() {
        return Err(e);
    }
    if record.collect.is_none() {
        let labels = dir.join("labels");
        remove_dir_if_present(&labels)?;
        let base = (round > 0).then(|| config.round_dir(round - 1).join("labels"));
        let policy = (round > 0).then(|| round_checkpoint(&config.out_dir, round - 1));
        record.collect = Some(collect_round(
            config,
            assets,
            set,
            device,
            (round, &labels),
            (base, policy),
            say,
        )?);
        if let Some(e) = stopped() {
            return Err(e);
        }
        save_record(&record_path, &record)?;
    }
    if record.train.is_none() {
        let model = dir.join("model");
        remove_dir_if_present(&model)?;
        record.train = Some(train_round(config, round, &dir, say, stop)?);
        if let Some(e) = stopped() {
            return Err(e);
        }
        save_record(&record_path, &record)?;
    }
    if record.validation.is_none() {
        if let Some(e) = stopped() {
            return Err(e);
        }
        record.validation = Some(validate_round(config, assets, shipped, device, round, say)?);
        save_record(&record_path, &record)?;
    }
    Ok(record)
}

#[allow(clippy::too_many_arguments)]
fn collect_round(
    config: &ImproveConfig,
    assets: &Path,
    set: &ObjectSet,
    device: &RenderDevice,
    (round, labels): (usize, &Path),
    (base, policy_checkpoint): (Option<PathBuf>, Option<PathBuf>),
    say: &(dyn Fn(&str) + Sync),
) -> Result<CollectRecord, ImproveError> {
    let start = Instant::now();
    let (objects, extra_objects) = collect::collect_objects(set, &[], config.extras_per_scene)?;
    let all: Vec<String> = objects.iter().chain(&extra_objects).cloned().collect();
    let mut sim = Sim::for_objects(assets, set, &all, config.physics.clone())?;
    let mut renderer = Renderer::new(device.clone());
    let bins = first_or_later(round, config.oracle_bins, config.bins_per_round);
    let collect_config = CollectConfig {
        objects,
        extra_objects,
        extras_per_scene: config.extras_per_scene,
        scenes: bins,
        first_seed: config.collect_first_seed(round),
        attempts_per_scene: config.attempts_per_bin,
        base_dir: base,
        out_dir: labels.to_path_buf(),
    };
    let who = match &policy_checkpoint {
        None => "the oracle".to_string(),
        Some(p) => format!(
            "round {}'s model ({})",
            round.saturating_sub(1),
            p.display()
        ),
    };
    say(&format!(
        "round {round}: {who} empties {bins} bins of {} attempts (seeds from {})",
        config.attempts_per_bin, collect_config.first_seed
    ));
    let mut policy = collect::collect_policy(
        policy_checkpoint.as_deref(),
        config.n_past_actions,
        config.temperature,
    )?;
    let report = collect::collect_labels(
        &mut sim,
        &mut renderer,
        &collect_config,
        policy.as_mut(),
        |p| {
            if p.attempt == 0 && (p.scene % 10 == 0 || p.scene + 1 == bins) {
                say(&format!("round {round}: bin {} of {bins}", p.scene + 1));
            }
        },
    )?;
    crate::util::fs::write_atomic(
        &labels.join("collect_report.json"),
        serde_json::to_string_pretty(&report)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    let failures_added: usize = report.failures_by_reason.values().sum();
    let record = CollectRecord {
        bins: report.scenes,
        attempts: report.attempts,
        labels_added: report.labels_added,
        failures_added,
        labels_total: report.base_labels + report.labels_added,
        failures_total: report.base_failures + failures_added,
        wall_s: start.elapsed().as_secs_f64(),
    };
    say(&format!(
        "round {round}: {} attempts, {} new labels, {} new failed grasps ({} labels and {} failures \
         in all), {:.0} s",
        record.attempts,
        record.labels_added,
        record.failures_added,
        record.labels_total,
        record.failures_total,
        record.wall_s
    ));
    Ok(record)
}

fn train_round(
    config: &ImproveConfig,
    round: usize,
    dir: &Path,
    say: &(dyn Fn(&str) + Sync),
    stop: &Arc<AtomicBool>,
) -> Result<TrainRecord, ImproveError> {
    let start = Instant::now();
    let model_dir = dir.join("model");
    let homework = TrainConfig::homework(ModelKind::Affordance, dir.join("labels"), model_dir);
    let epochs = first_or_later(round, config.first_epochs, config.round_epochs);
    let train_config = TrainConfig {
        epochs,
        augmentation: true,
        seed: config.seed,
        init_checkpoint: (round > 0).then(|| round_checkpoint(&config.out_dir, round - 1)),
        learning_rate: first_or_later(round, homework.learning_rate, config.round_learning_rate),
        input: config.input,
        deep: config.deep,
        other_objects_weight: config.other_objects_weight,
        // A round of a few epochs keeps its best epoch, not only epoch 0.
        checkpoint_every: 1,
        ..homework
    };
    say(&format!(
        "round {round}: training {epochs} epoch(s){}",
        match &train_config.init_checkpoint {
            Some(p) => format!(" from {}", p.display()),
            None => " from scratch".into(),
        }
    ));
    let (tx, rx) = std::sync::mpsc::channel();
    let best_test_loss = std::thread::scope(|scope| {
        let cfg = &train_config;
        // The worker owns the sender: the events end when it returns, error or not.
        let worker = scope.spawn(move || train(cfg, &tx, stop));
        for event in rx.iter() {
            if let Some(line) = event.log_line(cfg) {
                say(&format!("round {round}: {line}"));
            }
        }
        worker.join().map_err(|_| ImproveError::Record {
            path: cfg.out_dir.clone(),
            message: "the training thread panicked".into(),
        })
    })??;
    let checkpoint = round_checkpoint(&config.out_dir, round);
    if !checkpoint.exists() {
        return Err(ImproveError::NoCheckpoint {
            round,
            dir: train_config.out_dir.clone(),
        });
    }
    Ok(TrainRecord {
        epochs,
        best_test_loss,
        wall_s: start.elapsed().as_secs_f64(),
    })
}

fn validate_round(
    config: &ImproveConfig,
    assets: &Path,
    shipped: &ObjectSet,
    device: &RenderDevice,
    round: usize,
    say: &(dyn Fn(&str) + Sync),
) -> Result<ValidationRecord, ImproveError> {
    let checkpoint = round_checkpoint(&config.out_dir, round);
    let spec =
        PolicySpec::parse(&checkpoint.to_string_lossy(), Path::new("data")).map_err(|e| {
            ImproveError::Record {
                path: checkpoint.clone(),
                message: e.to_string(),
            }
        })?;
    let seeds = clutter::consecutive_seeds(VALIDATION_FIRST_SEED, config.validation_bins)?;
    let clutter_config = ClutterConfig {
        policies: vec![spec],
        seeds,
        attempts: crate::evaluation::protocol::EMPTY_BIN_ATTEMPTS,
        n_past_actions: 0,
        jobs: config.jobs.max(1),
        objects: shipped.names.clone(),
        object_set: shipped.dir.clone(),
        out_dir: config.round_dir(round).join("validation"),
        command_line: format!("pickmap improve (round {round} validation)"),
        physics: config.physics.clone(),
    };
    say(&format!(
        "round {round}: {} validation bins (seeds from {VALIDATION_FIRST_SEED})",
        config.validation_bins
    ));
    let report = clutter::run_clutter_on_set(&clutter_config, device, assets, shipped, &|done| {
        if done.done % 5 == 0 || done.done == done.total {
            say(&format!(
                "round {round}: validation bin {} of {}",
                done.done, done.total
            ));
        }
    })?;
    let s = &report.policies[0].summary;
    let record = ValidationRecord {
        bins: s.bins,
        left_mean: s.left_mean,
        left_se: s.left_se,
        worst: s.worst,
        gsr: s.gsr,
        lost_mean: s.lost_mean,
        transport: s.transport,
        wall_s: report.wall_s,
    };
    say(&format!(
        "round {round}: validation {:.2} ± {:.2} left (worst {}), grasp success {:.1} %, lost {:.2} a bin",
        record.left_mean,
        record.left_se,
        record.worst,
        100.0 * record.gsr,
        record.lost_mean
    ));
    Ok(record)
}

/// `first` for the oracle's round 0, `later` for the network's rounds.
fn first_or_later<T>(round: usize, first: T, later: T) -> T {
    if round == 0 { first } else { later }
}

/// The round with the fewest objects left on the validation bins (then fewer lost, then earlier).
pub fn choose(rounds: &[RoundRecord]) -> usize {
    let key = |r: &RoundRecord| {
        r.validation
            .as_ref()
            .map_or((f64::INFINITY, f64::INFINITY), |v| {
                (v.left_mean, v.lost_mean)
            })
    };
    (0..rounds.len())
        .min_by(|&a, &b| {
            let (ka, kb) = (key(&rounds[a]), key(&rounds[b]));
            ka.0.total_cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
        })
        .map_or(0, |i| rounds[i].round)
}

fn report_markdown(config: &ImproveConfig, rounds: &[RoundRecord], chosen: usize) -> String {
    let mut out = format!(
        "# Self-supervised rounds\n\nTraining seed {}, input {}{}, {} rounds after the oracle's; \
         collection bins of the five training objects plus {} procedural objects each (drawn from \
         {} that fit the jaw and {} too wide for it), {} attempts a bin, exploration temperature \
         {}, later rounds' learning rate {}; validation on {} bins \
         from seed {VALIDATION_FIRST_SEED} (all 15 objects, 25 attempts).\n\n\
         | round | chooser | bins | attempts | labels (new) | failures (new) | epochs | best test loss | \
         validation left ± se | worst | grasp success | lost a bin | wall s |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
        config.seed,
        config.input,
        if config.deep {
            ", the deep network"
        } else {
            ""
        },
        config.rounds,
        config.extras_per_scene,
        config.procedural_objects,
        config.unfit_objects,
        config.attempts_per_bin,
        config.temperature,
        config.round_learning_rate,
        config.validation_bins
    );
    let mut total_s = 0.0;
    for r in rounds {
        let (c, t, v) = (&r.collect, &r.train, &r.validation);
        let wall = c.as_ref().map_or(0.0, |c| c.wall_s)
            + t.as_ref().map_or(0.0, |t| t.wall_s)
            + v.as_ref().map_or(0.0, |v| v.wall_s);
        total_s += wall;
        let opt = |s: Option<String>| s.unwrap_or_else(|| "-".into());
        out += &format!(
            "| {}{} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.0} |\n",
            r.round,
            if r.round == chosen { " (chosen)" } else { "" },
            if r.round == 0 { "oracle" } else { "network" },
            opt(c.as_ref().map(|c| c.bins.to_string())),
            opt(c.as_ref().map(|c| c.attempts.to_string())),
            opt(c
                .as_ref()
                .map(|c| format!("{} (+{})", c.labels_total, c.labels_added))),
            opt(c
                .as_ref()
                .map(|c| format!("{} (+{})", c.failures_total, c.failures_added))),
            opt(t.as_ref().map(|t| t.epochs.to_string())),
            opt(t.as_ref().map(|t| format!("{:.5}", t.best_test_loss))),
            opt(v
                .as_ref()
                .map(|v| format!("{:.2} ± {:.2}", v.left_mean, v.left_se))),
            opt(v.as_ref().map(|v| v.worst.to_string())),
            opt(v.as_ref().map(|v| format!("{:.1} %", 100.0 * v.gsr))),
            opt(v.as_ref().map(|v| format!("{:.2}", v.lost_mean))),
            wall
        );
    }
    out += &format!(
        "\nThe validation bins chose round {chosen}; its weights are `{BEST_CHECKPOINT}`. Stage wall \
         time in all: {total_s:.0} s (a resumed run counts each stage once).\n"
    );
    out
}

fn read_record(path: &Path) -> Result<Option<RoundRecord>, ImproveError> {
    match std::fs::read_to_string(path) {
        Ok(text) => serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| ImproveError::Record {
                path: path.to_path_buf(),
                message: e.to_string(),
            }),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(ImproveError::Record {
            path: path.to_path_buf(),
            message: e.to_string(),
        }),
    }
}

fn save_record(path: &Path, record: &RoundRecord) -> Result<(), ImproveError> {
    let text = serde_json::to_string_pretty(record).map_err(|e| ImproveError::Record {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    Ok(crate::util::fs::write_atomic(path, text.as_bytes())?)
}

fn remove_dir_if_present(dir: &Path) -> Result<(), FsError> {
    match std::fs::remove_dir_all(dir) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(FsError::Io {
            path: dir.to_path_buf(),
            source: e,
        }),
        _ => Ok(()),
    }
}

fn copy_atomic(from: &Path, to: &Path) -> Result<(), FsError> {
    let bytes = std::fs::read(from).map_err(|source| FsError::Io {
        path: from.to_path_buf(),
        source,
    })?;
    crate::util::fs::write_atomic(to, &bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn round(round: usize, left: Option<(f64, f64)>) -> RoundRecord {
        RoundRecord {
            round,
            validation: left.map(|(left_mean, lost_mean)| ValidationRecord {
                bins: 10,
                left_mean,
                left_se: 0.3,
                worst: 5,
                gsr: 0.5,
                lost_mean,
                transport: 1.0,
                wall_s: 1.0,
            }),
            ..RoundRecord::default()
        }
    }

    #[test]
    fn the_fewest_left_wins_then_the_fewest_lost_then_the_earliest() {
        let rounds = [
            round(0, Some((4.0, 0.1))),
            round(1, Some((3.2, 0.3))),
            round(2, Some((3.2, 0.1))),
            round(3, Some((3.2, 0.1))),
            round(4, None),
        ];
        assert_eq!(choose(&rounds), 2);
        assert_eq!(choose(&rounds[..2]), 1);
        assert_eq!(choose(&[round(0, None)]), 0);
    }
}
