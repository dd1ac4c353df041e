//! The whole homework in one call: oracle labels, training of both models, the three evaluations
//! (and a random-grasp baseline), ending with a Markdown report. `quick` is the CI-sized version.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use crate::evaluation::protocol::{self, EMPTY_BIN_SEED, HOMEWORK_EMPTY_BIN_SEEDS};
use crate::evaluation::seeds::{EmptyBinSeedsSummary, EvalSeedsError, bin_dir};
use crate::evaluation::tasks::{
    AttemptRecord, EvalConfig, EvalError, EvalReport, EvalTask, run_eval,
};
use crate::labeling::oracle_labels::{LabelingConfig, LabelingError, label_with_oracle};
use crate::learning::model::{ModelError, ModelKind, Net};
use crate::learning::train::{TrainConfig, TrainError, train};
use crate::policy::{LearnedPolicy, Policy, RandomPolicy};
use crate::render::Renderer;
use crate::scene::object_set::Split;
use crate::scene::{ObjectSet, SceneError, Workcell};
use crate::sim::{Sim, SimError};

#[derive(Debug, Clone)]
pub struct PipelineConfig {
    pub out_dir: PathBuf,
    pub quick: bool,
    pub seed: u64,
    /// The physics recipe of every simulated step.
    pub physics: crate::sim::PhysicsParams,
}

/// Affordance epochs of the quick pipeline: with the homework protocol (Adam 1e-3, augmentation,
/// seed 0) the epoch-15 checkpoint is the first that picks clearly better than random (5 of 15 on
/// pick_training against the random baseline's 1, measured on the dev machine); epoch 10's still
/// peaks in an image corner.
pub const QUICK_AFFORDANCE_EPOCHS: usize = 16;

/// Action-regression epochs of the quick pipeline (plumbing only: it learns little in 201).
pub const QUICK_REGRESSION_EPOCHS: usize = 2;

impl PipelineConfig {
    fn epochs(&self, kind: ModelKind) -> usize {
        match (self.quick, kind) {
            (false, _) => kind.default_epochs(),
            (true, ModelKind::Affordance) => QUICK_AFFORDANCE_EPOCHS,
            (true, ModelKind::ActionRegression) => QUICK_REGRESSION_EPOCHS,
        }
    }

    /// pick_training keeps the homework's 3 attempts even when quick (it is the check against the
    /// random baseline); quick pick_testing tries each object once.
    fn attempts_per_object(&self, task: EvalTask) -> usize {
        if self.quick && task == EvalTask::PickTesting {
            1
        } else {
            protocol::PICK_ATTEMPTS_PER_OBJECT
        }
    }

    fn empty_bin_seeds(&self) -> Vec<u64> {
        if self.quick {
            vec![EMPTY_BIN_SEED]
        } else {
            HOMEWORK_EMPTY_BIN_SEEDS.to_vec()
        }
    }

    fn empty_bin_attempts(&self) -> usize {
        if self.quick {
            5
        } else {
            protocol::EMPTY_BIN_ATTEMPTS
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error(transparent)]
    Labeling(#[from] LabelingError),
    #[error(transparent)]
    Train(#[from] TrainError),
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    Eval(#[from] EvalError),
    #[error(transparent)]
    EvalSeeds(#[from] EvalSeedsError),
    #[error(transparent)]
    Fs(#[from] crate::util::fs::FsError),
}

/// One trained model.
#[derive(Debug, Clone)]
pub struct TrainedModel {
    pub kind: ModelKind,
    pub epochs: usize,
    pub best_test_loss: f64,
    pub wall_s: f64,
    pub dir: PathBuf,
}

/// What the pipeline did.
#[derive(Debug)]
pub struct PipelineReport {
    pub labels: usize,
    pub labeling_s: f64,
    pub models: Vec<TrainedModel>,
    /// (policy name, report) for every evaluation run.
    pub evals: Vec<(String, EvalReport)>,
    pub report_path: PathBuf,
}

impl PipelineReport {
    /// The report of `policy` on `task` (the first seed for empty_bin).
    pub fn eval(&self, policy: &str, task: EvalTask) -> Option<&EvalReport> {
        self.evals
            .iter()
            .find(|(p, r)| p == policy && r.task == task)
            .map(|(_, r)| r)
    }
}

/// Runs labels -> training -> evaluations -> `report.md` under `config.out_dir`.
pub fn run_pipeline(
    assets: &Path,
    set: &ObjectSet,
    renderer: &mut Renderer,
    config: &PipelineConfig,
    mut log: impl FnMut(&str),
) -> Result<PipelineReport, PipelineError> {
    let out = &config.out_dir;
    let models: Vec<_> = set
        .names
        .iter()
        .map(|n| set.load(n))
        .collect::<Result<_, _>>()?;
    let mut sim = Sim::with_physics(Workcell::load(assets)?, models, config.physics.clone())?;
    let training = set.names_in(Split::Train)?;
    let testing = set.names_in(Split::Test)?;

    let start = Instant::now();
    let labels_dir = out.join("labels");
    let stats = label_with_oracle(
        &mut sim,
        renderer,
        &LabelingConfig {
            objects: training.clone(),
            per_object: protocol::LABELS_PER_OBJECT,
            out_dir: labels_dir.clone(),
            max_tries: protocol::LABEL_MAX_TRIES,
            max_skips: protocol::LABEL_MAX_SKIPS,
        },
        |_| {},
    )?;
    let labels: usize = stats.iter().map(|s| s.labels).sum();
    let labeling_s = start.elapsed().as_secs_f64();
    log(&format!("labels: {labels} in {labeling_s:.1} s"));

    let mut trained = Vec::new();
    for kind in [ModelKind::Affordance, ModelKind::ActionRegression] {
        let dir = out.join(kind.name());
        let train_config = TrainConfig {
            epochs: config.epochs(kind),
            seed: config.seed,
            ..TrainConfig::homework(kind, labels_dir.clone(), dir.clone())
        };
        let start = Instant::now();
        let (tx, rx) = std::sync::mpsc::channel();
        let best_test_loss = train(&train_config, &tx, &Arc::new(AtomicBool::new(false)))?;
        drop(rx);
        let wall_s = start.elapsed().as_secs_f64();
        log(&format!(
            "trained {} for {} epochs in {wall_s:.0} s: best test loss {best_test_loss:.5}",
            kind.name(),
            train_config.epochs
        ));
        trained.push(TrainedModel {
            kind,
            epochs: train_config.epochs,
            best_test_loss,
            wall_s,
            dir,
        });
    }

    let mut evals = Vec::new();
    let mut policies: Vec<(String, Option<PathBuf>)> = trained
        .iter()
        .map(|m| {
            (
                m.kind.name().to_string(),
                Some(m.dir.join("best.safetensors")),
            )
        })
        .collect();
    policies.push(("random".into(), None));
    let mut bin_summaries: Vec<(String, EmptyBinSeedsSummary)> = Vec::new();
    for (name, checkpoint) in &policies {
        let mut runs: Vec<(EvalTask, Vec<String>, u64, PathBuf)> = vec![
            (
                EvalTask::PickTraining,
                training.clone(),
                EMPTY_BIN_SEED,
                out.join(name),
            ),
            (
                EvalTask::PickTesting,
                testing.clone(),
                EMPTY_BIN_SEED,
                out.join(name),
            ),
        ];
        for seed in config.empty_bin_seeds() {
            runs.push((
                EvalTask::EmptyBin,
                set.names.clone(),
                seed,
                bin_dir(&out.join(name), seed),
            ));
        }
        for (task, objects, seed, out_dir) in runs {
            let mut policy: Box<dyn Policy> = match checkpoint {
                Some(path) => {
                    let kind = trained
                        .iter()
                        .find(|m| m.kind.name() == name)
                        .map(|m| m.kind)
                        .unwrap_or(ModelKind::Affordance);
                    let net = Net::load(kind, path, &candle_core::Device::Cpu)?.0;
                    Box::new(LearnedPolicy::new(net, name.clone(), 0, Some(path.clone())))
                }
                // Seeded by the run's own seed, as `eval --seeds` seeds it for each bin.
                None => Box::new(RandomPolicy::new(seed)),
            };
            let eval_config = EvalConfig {
                task,
                objects,
                seed,
                attempts_per_object: config.attempts_per_object(task),
                empty_bin_attempts: config.empty_bin_attempts(),
                n_past_actions: 0,
                out_dir,
                checkpoint: checkpoint.clone(),
                command_line: format!("pipeline{}", if config.quick { " --quick" } else { "" }),
            };
            let report = run_eval(
                &mut sim,
                renderer,
                policy.as_mut(),
                &eval_config,
                &mut |_: &AttemptRecord, _: &Sim| {},
            )?;
            log(&format!(
                "{name} {} (seed {seed}): {}/{} successes{}",
                task.name(),
                report.successes,
                report.attempts.len(),
                report
                    .objects_left
                    .map(|l| format!(", {l} left"))
                    .unwrap_or_default()
            ));
            evals.push((name.clone(), report));
        }
        let bins = (evals.iter())
            .filter(|(n, r)| n == name && r.task == EvalTask::EmptyBin)
            .map(|(_, r)| r);
        let summary = EmptyBinSeedsSummary::from_reports(bins, &out.join(name))?;
        summary.write(&out.join(name))?;
        log(&format!("{name} empty_bin {}", summary.verdict_line()));
        bin_summaries.push((name.clone(), summary));
    }

    let report_path = out.join("report.md");
    let markdown = markdown_report(
        config,
        labels,
        labeling_s,
        &trained,
        &evals,
        &bin_summaries,
        out,
    );
    crate::util::fs::write_atomic(&report_path, markdown.as_bytes())?;
    Ok(PipelineReport {
        labels,
        labeling_s,
        models: trained,
        evals,
        report_path,
    })
}

fn relative(path: &Path, base: &Path) -> String {
    path.strip_prefix(base)
        .unwrap_or(path)
        .display()
        .to_string()
}

fn markdown_report(
    config: &PipelineConfig,
    labels: usize,
    labeling_s: f64,
    trained: &[TrainedModel],
    evals: &[(String, EvalReport)],
    bin_summaries: &[(String, EmptyBinSeedsSummary)],
    out: &Path,
) -> String {
    let mut s = format!(
        "# pickmap pipeline{}\n\nOracle labels: {labels} in {labeling_s:.1} s.\n\n## Training\n\n| model | epochs | best test loss | wall time |\n|---|---|---|---|\n",
        if config.quick { " (quick)" } else { "" }
    );
    for m in trained {
        s += &format!(
            "| {} | {} | {:.5} | {:.0} s |\n",
            m.kind.name(),
            m.epochs,
            m.best_test_loss,
            m.wall_s
        );
    }
    for m in trained {
        s += &format!(
            "\n{} loss curve (train blue, test orange, log scale):\n\n![]({})\n",
            m.kind.name(),
            relative(&m.dir.join("loss_curve.png"), out)
        );
    }
    s += "\n## Evaluations\n\n| policy | task | seed | attempts | successes | success rate | objects left | wall time |\n|---|---|---|---|---|---|---|---|\n";
    for (name, r) in evals {
        s += &format!(
            "| {name} | {} | {} | {} | {} | {:.1}% | {} | {:.1} s |\n",
            r.task.name(),
            if r.task == EvalTask::EmptyBin {
                r.seed.to_string()
            } else {
                "homework".into()
            },
            r.attempts.len(),
            r.successes,
            100.0 * r.success_rate,
            r.objects_left
                .map(|l| l.to_string())
                .unwrap_or_else(|| "-".into()),
            r.wall_s
        );
    }
    s += "\n";
    for (name, summary) in bin_summaries {
        s += &format!("- {name}, empty_bin {}\n", summary.verdict_line());
    }
    if let Some((_, r)) = evals
        .iter()
        .find(|(n, r)| n == "affordance" && r.task == EvalTask::PickTraining)
        && let Some(a) = r.attempts.first()
    {
        s += &format!(
            "\nFirst affordance pick_training attempt ({}):\n\n![]({})\n",
            if a.success { "success" } else { "failure" },
            relative(
                &out.join("affordance")
                    .join(EvalTask::PickTraining.vis_dir_name())
                    .join(&a.visualisation),
                out
            )
        );
    }
    s
}
