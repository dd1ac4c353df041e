//! The clutter benchmark (`pickmap bench clutter`): every policy empties the same seeded bins (paired),
//! on worker threads that each own a simulator and a renderer, and the bins are summarised with the
//! statistics that can tell two policies apart (see [`report`]).

pub mod report;

use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use crate::evaluation::attempt::BinSpec;
use crate::evaluation::attempt::{AttemptError, NoObserver, run_bin};
use crate::geometry::camera::Camera;
use crate::policy::{PolicySpec, PolicySpecError};
use crate::render::{RenderDevice, Renderer};
use crate::sim::{Sim, SimError};

pub use report::{BinRecord, ClutterReport, PairedDifference, PolicyResult, PolicySummary};

/// The first seed of the evaluation bins: away from the labeling seeds (`n*100 + i`), the pick
/// tasks' (`+10000`), the homework's five, validation (40000000+) and data collection (30000000+).
pub const EVALUATION_FIRST_SEED: u64 = 50_000_000;
/// The first seed of the validation bins (model selection).
pub const VALIDATION_FIRST_SEED: u64 = 40_000_000;
/// Bins in the default benchmark.
pub const DEFAULT_BINS: usize = 30;
/// More bins than this in one run is almost surely a typo.
pub const MAX_BINS: usize = 10_000;

#[derive(Debug, Clone)]
pub struct ClutterConfig {
    /// Each policy empties every bin.
    pub policies: Vec<PolicySpec>,
    /// One bin per seed, in this order.
    pub seeds: Vec<u64>,
    /// Attempt budget per bin.
    pub attempts: usize,
    /// Failure suppression of the learned policies (the last K attempts of the bin).
    pub n_past_actions: usize,
    /// Worker threads.
    pub jobs: usize,
    /// Every bin drops all of these.
    pub objects: Vec<String>,
    /// Recorded in the report.
    pub object_set: PathBuf,
    pub out_dir: PathBuf,
    pub command_line: String,
    /// The physics recipe every bin runs (recorded in the report).
    pub physics: crate::sim::PhysicsParams,
}

#[derive(Debug, thiserror::Error)]
pub enum ClutterError {
    #[error("no bins to run (--bins must be at least 1)")]
    NoBins,
    #[error("{count} bins is more than {MAX_BINS}")]
    TooManyBins { count: usize },
    #[error("no policy given (name at least one --policy)")]
    NoPolicies,
    #[error("policy '{label}' is given twice (each policy is one column of the paired comparison)")]
    DuplicatePolicy { label: String },
    #[error("seed {seed} is listed twice (bins are paired by seed)")]
    DuplicateSeed { seed: u64 },
    #[error("the attempt budget is 0: no bin would make an attempt")]
    NoAttempts,
    #[error("--jobs must be at least 1")]
    NoJobs,
    #[error("no objects to drop into the bins")]
    NoObjects,
    #[error("cannot use the output folder {path}: {source}")]
    Output {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("the output {path} is a file, not a folder")]
    OutputIsFile { path: PathBuf },
    #[error(transparent)]
    Fs(#[from] crate::util::fs::FsError),
    #[error(transparent)]
    Policy(#[from] Box<PolicySpecError>),
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error(transparent)]
    Scene(#[from] crate::scene::SceneError),
    #[error("--first-seed {first_seed} + --bins {bins} runs past the largest seed")]
    SeedOverflow { first_seed: u64, bins: usize },
    #[error("bin with seed {seed}, policy {policy}: {source}")]
    Bin {
        seed: u64,
        policy: String,
        source: Box<AttemptError>,
    },
    #[error("a worker thread panicked")]
    WorkerPanicked,
}

impl ClutterConfig {
    /// Checks everything that can be checked before a bin runs, loading each policy once.
    pub fn validate(&self) -> Result<(), ClutterError> {
        if self.seeds.is_empty() {
            return Err(ClutterError::NoBins);
        }
        if self.seeds.len() > MAX_BINS {
            return Err(ClutterError::TooManyBins {
                count: self.seeds.len(),
            });
        }
        let mut seen = std::collections::BTreeSet::new();
        if let Some(&seed) = self.seeds.iter().find(|s| !seen.insert(**s)) {
            return Err(ClutterError::DuplicateSeed { seed });
        }
        if self.policies.is_empty() {
            return Err(ClutterError::NoPolicies);
        }
        for (i, p) in self.policies.iter().enumerate() {
            if self.policies[..i].iter().any(|q| q.label() == p.label()) {
                return Err(ClutterError::DuplicatePolicy {
                    label: p.label().to_string(),
                });
            }
        }
        if self.attempts == 0 {
            return Err(ClutterError::NoAttempts);
        }
        if self.jobs == 0 {
            return Err(ClutterError::NoJobs);
        }
        if self.objects.is_empty() {
            return Err(ClutterError::NoObjects);
        }
        if self.out_dir.is_file() {
            return Err(ClutterError::OutputIsFile {
                path: self.out_dir.clone(),
            });
        }
        for p in &self.policies {
            p.build(self.n_past_actions, 0).map_err(Box::new)?;
        }
        Ok(())
    }
}

/// Creates the output folder and checks a file can be written there, so a folder that cannot take
/// the report fails before the first bin and not after the last.
fn prepare_output(dir: &std::path::Path) -> Result<(), ClutterError> {
    let err = |source: std::io::Error| ClutterError::Output {
        path: dir.to_path_buf(),
        source,
    };
    std::fs::create_dir_all(dir).map_err(err)?;
    let probe = dir.join(format!(".pickmap-write-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(err)?;
    std::fs::remove_file(&probe).map_err(err)
}

/// One finished bin, for progress reports.
#[derive(Debug, Clone)]
pub struct BinDone<'a> {
    pub policy: &'a str,
    pub record: &'a BinRecord,
    pub done: usize,
    pub total: usize,
}

/// The seeds `first_seed`, `first_seed + 1`, ... of `bins` bins.
pub fn consecutive_seeds(first_seed: u64, bins: usize) -> Result<Vec<u64>, ClutterError> {
    if bins > MAX_BINS {
        return Err(ClutterError::TooManyBins { count: bins });
    }
    (0..bins as u64)
        .map(|i| first_seed.checked_add(i))
        .collect::<Option<Vec<u64>>>()
        .ok_or(ClutterError::SeedOverflow { first_seed, bins })
}

impl std::fmt::Display for BinDone<'_> {
    /// One progress line: `[3/60] oracle seed 50000001: 3 left, 12 moved, 0 lost, 12/25 successes (5.3 s)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let r = self.record;
        write!(
            f,
            "[{}/{}] {} seed {}: {} left, {} moved, {} lost, {}/{} successes ({:.1} s)",
            self.done,
            self.total,
            self.policy,
            r.seed,
            r.left,
            r.moved,
            r.lost,
            r.successes,
            r.attempts,
            r.wall_s
        )
    }
}

/// [`run_clutter`] on the objects `config.objects` of `set`, in the workcell under `assets`.
pub fn run_clutter_on_set(
    config: &ClutterConfig,
    device: &RenderDevice,
    assets: &std::path::Path,
    set: &crate::scene::ObjectSet,
    on_bin: &(dyn Fn(&BinDone) + Sync),
) -> Result<ClutterReport, ClutterError> {
    let workcell = crate::scene::Workcell::load(assets)?;
    let models = (config.objects.iter())
        .map(|n| set.load(n))
        .collect::<Result<Vec<_>, _>>()?;
    let make_sim = || Sim::with_physics(workcell.clone(), models.clone(), config.physics.clone());
    run_clutter(config, device, &make_sim, on_bin)
}

/// Runs every (policy, bin) pair on `config.jobs` worker threads; each worker builds its own
/// simulator with `make_sim`, its own renderer on a clone of `device`, and its own policies. A bin's
/// record depends only on its seed and policy, never on the worker or the order. Writes
/// `clutter.json` and `clutter.md` (atomically) into `config.out_dir`.
pub fn run_clutter(
    config: &ClutterConfig,
    device: &RenderDevice,
    make_sim: &(dyn Fn() -> Result<Sim, SimError> + Sync),
    on_bin: &(dyn Fn(&BinDone) + Sync),
) -> Result<ClutterReport, ClutterError> {
    config.validate()?;
    prepare_output(&config.out_dir)?;
    // A report from an earlier run must not pass for this one's if this one fails.
    for name in [report::JSON_FILE, report::MARKDOWN_FILE] {
        crate::util::fs::remove_if_present(&config.out_dir.join(name))?;
    }
    let start = Instant::now();
    let (n_policies, n_bins) = (config.policies.len(), config.seeds.len());
    let total = n_policies * n_bins;
    // Bin-major order, so the policies progress together and a stopped run has paired bins.
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<BinRecord>>> = Mutex::new(vec![None; total]);
    let failure: Mutex<Option<ClutterError>> = Mutex::new(None);
    let workers = config.jobs.min(total);
    let worker = || -> Result<(), ClutterError> {
        let mut sim = make_sim()?;
        let mut renderer = Renderer::new(device.clone());
        let mut policies = (config.policies.iter())
            .map(|p| p.build(config.n_past_actions, 0))
            .collect::<Result<Vec<_>, _>>()
            .map_err(Box::new)?;
        let camera = Camera::homework_top_down();
        loop {
            if failure.lock().map(|f| f.is_some()).unwrap_or(true) {
                return Ok(());
            }
            let unit = next.fetch_add(1, Ordering::Relaxed);
            if unit >= total {
                return Ok(());
            }
            let (bin, p) = (unit / n_policies, unit % n_policies);
            let seed = config.seeds[bin];
            let t = Instant::now();
            let spec = BinSpec {
                seed,
                objects: &config.objects,
                attempts: config.attempts,
                visualisation_dir: None,
            };
            let attempts = run_bin::<AttemptError>(
                &mut sim,
                &mut renderer,
                &camera,
                policies[p].as_mut(),
                &spec,
                &mut NoObserver,
            )
            .map_err(|source| ClutterError::Bin {
                seed,
                policy: config.policies[p].label().to_string(),
                source: Box::new(source),
            })?;
            let record = BinRecord::from_bin(
                seed,
                config.objects.len(),
                &attempts,
                &sim,
                t.elapsed().as_secs_f64(),
            );
            let finished = done.fetch_add(1, Ordering::Relaxed) + 1;
            on_bin(&BinDone {
                policy: config.policies[p].label(),
                record: &record,
                done: finished,
                total,
            });
            results.lock().map_err(|_| ClutterError::WorkerPanicked)?[p * n_bins + bin] =
                Some(record);
        }
    };
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers)
            .map(|_| {
                scope.spawn(|| {
                    // A panicking worker stops the others too (they check `failure` between bins).
                    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(&worker))
                        .unwrap_or(Err(ClutterError::WorkerPanicked));
                    if let (Err(e), Ok(mut f)) = (result, failure.lock()) {
                        f.get_or_insert(e);
                    }
                })
            })
            .collect();
        for h in handles {
            if let (Err(_), Ok(mut f)) = (h.join(), failure.lock()) {
                f.get_or_insert(ClutterError::WorkerPanicked);
            }
        }
    });
    if let Some(e) = failure
        .into_inner()
        .map_err(|_| ClutterError::WorkerPanicked)?
    {
        return Err(e);
    }
    let mut records = results
        .into_inner()
        .map_err(|_| ClutterError::WorkerPanicked)?;
    let mut policies = Vec::with_capacity(n_policies);
    for (p, spec) in config.policies.iter().enumerate() {
        let per_bin: Vec<BinRecord> = records[p * n_bins..(p + 1) * n_bins]
            .iter_mut()
            .map(|r| r.take().ok_or(ClutterError::WorkerPanicked))
            .collect::<Result<_, _>>()?;
        policies.push(PolicyResult::new(spec, per_bin));
    }
    let report = ClutterReport::new(config, policies, workers, start.elapsed().as_secs_f64());
    report.write(&config.out_dir)?;
    Ok(report)
}
