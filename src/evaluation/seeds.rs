//! empty_bin over several scene seeds (the homework's five by default): one report per bin, and the mean and worst objects left against the evaluation target.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::evaluation::protocol::HOMEWORK_EMPTY_BIN_SEEDS;
use crate::evaluation::tasks::{
    EvalConfig, EvalError, EvalObserver, EvalReport, EvalTask, run_eval,
};
use crate::policy::Policy;
use crate::render::Renderer;
use crate::sim::Sim;
use crate::util::fs::write_atomic;

/// A parsed `--seeds` list: `homework`, seeds separated by commas, or ranges `A..=B`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SeedList(pub Vec<u64>);

impl std::str::FromStr for SeedList {
    type Err = SeedListError;
    fn from_str(s: &str) -> Result<Self, SeedListError> {
        parse_seed_list(s).map(SeedList)
    }
}

/// Target: mean objects left over the bins at most this...
pub const TARGET_MEAN_OBJECTS_LEFT: f64 = 2.0;
/// ...and no bin above this (the homework's own threshold).
pub const TARGET_WORST_OBJECTS_LEFT: usize = 3;
/// More bins than this in one run is almost surely a typo in a range.
pub const MAX_SEEDS: usize = 10_000;
/// The summary's file name, in the run's output folder.
pub const SUMMARY_FILE: &str = "empty_bin_seeds.json";

#[derive(Debug, thiserror::Error)]
pub enum SeedListError {
    #[error("seed list is empty (give e.g. `homework`, `10000000,1,2` or `20000000..=20000009`)")]
    Empty,
    #[error("`{item}` in the seed list is not a seed (a whole number, `A..=B`, or `homework`)")]
    NotASeed { item: String },
    #[error("the range {first}..={last} in the seed list runs backwards")]
    Backwards { first: u64, last: u64 },
    #[error("seed {seed} is listed twice (each bin writes its own folder)")]
    Duplicate { seed: u64 },
    #[error("the seed list names {count} bins, more than {MAX_SEEDS}")]
    TooMany { count: u64 },
}

/// Parses `homework` (the five seeds of the target), seeds separated by commas, and inclusive
/// ranges `A..=B`, in the order given.
pub fn parse_seed_list(text: &str) -> Result<Vec<u64>, SeedListError> {
    let mut seeds: Vec<u64> = Vec::new();
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let range = if item == "homework" {
            None
        } else if let Some((a, b)) = item.split_once("..=") {
            let parse = |s: &str| {
                s.trim()
                    .parse::<u64>()
                    .map_err(|_| SeedListError::NotASeed {
                        item: item.to_string(),
                    })
            };
            let (first, last) = (parse(a)?, parse(b)?);
            if last < first {
                return Err(SeedListError::Backwards { first, last });
            }
            Some((first, last))
        } else {
            let seed = item.parse::<u64>().map_err(|_| SeedListError::NotASeed {
                item: item.to_string(),
            })?;
            Some((seed, seed))
        };
        let added: Vec<u64> = match range {
            None => HOMEWORK_EMPTY_BIN_SEEDS.to_vec(),
            Some((first, last)) => {
                let count = (last - first).saturating_add(1) + seeds.len() as u64;
                if count > MAX_SEEDS as u64 {
                    return Err(SeedListError::TooMany { count });
                }
                (first..=last).collect()
            }
        };
        for seed in added {
            if seeds.contains(&seed) {
                return Err(SeedListError::Duplicate { seed });
            }
            seeds.push(seed);
        }
    }
    if seeds.is_empty() {
        return Err(SeedListError::Empty);
    }
    Ok(seeds)
}

/// The folder one bin's `eval_empty_bin_vis/` goes in.
pub fn bin_dir(out_dir: &Path, seed: u64) -> PathBuf {
    out_dir.join(format!("empty_bin_seed{seed}"))
}

/// One bin of a multi-seed run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BinResult {
    pub seed: u64,
    pub objects_left: usize,
    pub objects_moved: usize,
    pub objects_lost: usize,
    pub attempts: usize,
    pub successes: usize,
    pub wall_s: f64,
    /// Failed attempts by failure reason (`stuck_in_gripper` after a wedged place ends a bin early
    /// in effect; a long run of `missed` at one pixel is an argmax repeating itself).
    pub failures: BTreeMap<String, usize>,
    /// That bin's full report.
    pub results: PathBuf,
}

/// Several empty_bin runs of one policy, summarised.
#[derive(Debug, Clone, Serialize)]
pub struct EmptyBinSeedsSummary {
    pub model: String,
    pub checkpoint: Option<PathBuf>,
    pub checkpoint_hash: Option<String>,
    pub n_past_actions: usize,
    pub command_line: String,
    pub bins: Vec<BinResult>,
    pub mean_objects_left: f64,
    pub worst_objects_left: usize,
    pub target_mean_objects_left: f64,
    pub target_worst_objects_left: usize,
    /// Mean at most the target mean and no bin above the target worst. Stated for the homework's
    /// five seeds; on other seeds it is the same rule applied to them.
    pub meets_target: bool,
    /// The bins' wall times added up.
    pub wall_s: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum EvalSeedsError {
    #[error(transparent)]
    Eval(#[from] EvalError),
    #[error("several seeds are an empty_bin option; {task} has its own fixed seeds")]
    NotEmptyBin { task: &'static str },
    #[error("no seeds to run")]
    NoSeeds,
    #[error("cannot make the policy for seed {seed}: {source}")]
    Policy {
        seed: u64,
        source: crate::policy::PolicySpecError,
    },
    #[error("the report for seed {seed} has no objects-left count (not an empty_bin report)")]
    NotABinReport { seed: u64 },
    #[error(transparent)]
    Fs(#[from] crate::util::fs::FsError),
}

impl EmptyBinSeedsSummary {
    /// Summarises finished empty_bin reports, each written under `bin_dir(out_dir, seed)`.
    pub fn from_reports<'a>(
        reports: impl IntoIterator<Item = &'a EvalReport>,
        out_dir: &Path,
    ) -> Result<Self, EvalSeedsError> {
        let reports: Vec<&EvalReport> = reports.into_iter().collect();
        let first = *reports.first().ok_or(EvalSeedsError::NoSeeds)?;
        let bins = reports
            .iter()
            .map(|r| {
                let missing = EvalSeedsError::NotABinReport { seed: r.seed };
                Ok(BinResult {
                    seed: r.seed,
                    objects_left: r.objects_left.ok_or(missing)?,
                    objects_moved: r.objects_moved.unwrap_or(0),
                    objects_lost: r.objects_lost.unwrap_or(0),
                    attempts: r.attempts.len(),
                    successes: r.successes,
                    wall_s: r.wall_s,
                    failures: failure_counts(r),
                    results: bin_dir(out_dir, r.seed)
                        .join(EvalTask::EmptyBin.vis_dir_name())
                        .join("results.json"),
                })
            })
            .collect::<Result<Vec<_>, EvalSeedsError>>()?;
        let (mean, worst) = mean_and_worst(bins.iter().map(|b| b.objects_left));
        Ok(Self {
            model: first.model.clone(),
            checkpoint: first.checkpoint.clone(),
            checkpoint_hash: first.checkpoint_hash.clone(),
            n_past_actions: first.n_past_actions,
            command_line: first.command_line.clone(),
            mean_objects_left: mean,
            worst_objects_left: worst,
            target_mean_objects_left: TARGET_MEAN_OBJECTS_LEFT,
            target_worst_objects_left: TARGET_WORST_OBJECTS_LEFT,
            meets_target: meets_target(mean, worst),
            wall_s: bins.iter().map(|b| b.wall_s).sum(),
            bins,
        })
    }

    /// Writes `out_dir/empty_bin_seeds.json` atomically; returns its path.
    pub fn write(&self, out_dir: &Path) -> Result<PathBuf, EvalSeedsError> {
        let path = out_dir.join(SUMMARY_FILE);
        let json = serde_json::to_string_pretty(self).expect("summary serialises");
        write_atomic(&path, json.as_bytes())?;
        Ok(path)
    }

    /// One line: the objects left per seed, the mean, the worst and the verdict.
    pub fn verdict_line(&self) -> String {
        let per_bin: Vec<String> = self
            .bins
            .iter()
            .map(|b| b.objects_left.to_string())
            .collect();
        format!(
            "objects left over {} bins: {} -> mean {:.2}, worst {} (target: mean at most {}, none above {}): {}",
            self.bins.len(),
            per_bin.join(", "),
            self.mean_objects_left,
            self.worst_objects_left,
            self.target_mean_objects_left,
            self.target_worst_objects_left,
            if self.meets_target { "met" } else { "not met" }
        )
    }

    /// The table printed after a multi-seed run.
    pub fn table(&self) -> String {
        let mut s = format!(
            "empty_bin with {} over {} seeds\n{:>10} {:>5} {:>6} {:>5} {:>9} {:>8}  failures\n",
            self.model,
            self.bins.len(),
            "seed",
            "left",
            "moved",
            "lost",
            "successes",
            "wall"
        );
        for b in &self.bins {
            let failures: Vec<String> =
                b.failures.iter().map(|(r, n)| format!("{r} {n}")).collect();
            s += &format!(
                "{:>10} {:>5} {:>6} {:>5} {:>6}/{:<2} {:>7.1}s  {}\n",
                b.seed,
                b.objects_left,
                b.objects_moved,
                b.objects_lost,
                b.successes,
                b.attempts,
                b.wall_s,
                failures.join(", ")
            );
        }
        s + &self.verdict_line()
    }
}

fn failure_counts(report: &EvalReport) -> BTreeMap<String, usize> {
    let mut counts = BTreeMap::new();
    for a in report.attempts.iter().filter(|a| !a.success) {
        if let Some(reason) = a.failure_reason {
            *counts.entry(reason.name().to_string()).or_insert(0) += 1;
        }
    }
    counts
}

fn mean_and_worst(left: impl Iterator<Item = usize>) -> (f64, usize) {
    let (mut sum, mut count, mut worst) = (0usize, 0usize, 0usize);
    for l in left {
        sum += l;
        count += 1;
        worst = worst.max(l);
    }
    (sum as f64 / count.max(1) as f64, worst)
}

fn meets_target(mean: f64, worst: usize) -> bool {
    // Means of five whole numbers are exact in f64 only up to rounding; compare with a margin.
    mean <= TARGET_MEAN_OBJECTS_LEFT + 1e-9 && worst <= TARGET_WORST_OBJECTS_LEFT
}

/// Runs empty_bin once per seed with a fresh policy from `make_policy(seed)` (so each bin matches a
/// single `--seed` run), each into `bin_dir(template.out_dir, seed)`, and writes the summary to
/// `template.out_dir/empty_bin_seeds.json` (atomically, after the last bin; an old one is removed
/// first so a failed run leaves none).
pub fn run_empty_bin_seeds(
    sim: &mut Sim,
    renderer: &mut Renderer,
    make_policy: &mut dyn FnMut(u64) -> Result<Box<dyn Policy>, crate::policy::PolicySpecError>,
    template: &EvalConfig,
    seeds: &[u64],
    on_bin_start: &mut dyn FnMut(u64),
    observer: &mut dyn EvalObserver,
) -> Result<EmptyBinSeedsSummary, EvalSeedsError> {
    if template.task != EvalTask::EmptyBin {
        return Err(EvalSeedsError::NotEmptyBin {
            task: template.task.name(),
        });
    }
    if seeds.is_empty() {
        return Err(EvalSeedsError::NoSeeds);
    }
    let summary_path = template.out_dir.join(SUMMARY_FILE);
    crate::util::fs::remove_if_present(&summary_path)?;
    let mut reports = Vec::with_capacity(seeds.len());
    for &seed in seeds {
        on_bin_start(seed);
        let config = EvalConfig {
            seed,
            out_dir: bin_dir(&template.out_dir, seed),
            ..template.clone()
        };
        let mut policy =
            make_policy(seed).map_err(|source| EvalSeedsError::Policy { seed, source })?;
        reports.push(run_eval(sim, renderer, policy.as_mut(), &config, observer)?);
    }
    let summary = EmptyBinSeedsSummary::from_reports(&reports, &template.out_dir)?;
    summary.write(&template.out_dir)?;
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_lists_parse_in_order() {
        assert_eq!(
            parse_seed_list("homework").unwrap(),
            vec![10_000_000, 1, 2, 3, 4]
        );
        assert_eq!(parse_seed_list("7, 5,9").unwrap(), vec![7, 5, 9]);
        assert_eq!(
            parse_seed_list("20..=23,5").unwrap(),
            vec![20, 21, 22, 23, 5]
        );
        assert_eq!(
            parse_seed_list("homework,5..=9").unwrap(),
            vec![10_000_000, 1, 2, 3, 4, 5, 6, 7, 8, 9]
        );
    }

    #[test]
    fn bad_seed_lists_say_what_is_wrong() {
        assert!(matches!(parse_seed_list(""), Err(SeedListError::Empty)));
        assert!(matches!(parse_seed_list(" , "), Err(SeedListError::Empty)));
        assert!(
            matches!(parse_seed_list("1,x"), Err(SeedListError::NotASeed { item }) if item == "x")
        );
        assert!(matches!(
            parse_seed_list("1..5"),
            Err(SeedListError::NotASeed { .. })
        ));
        assert!(matches!(
            parse_seed_list("-3"),
            Err(SeedListError::NotASeed { .. })
        ));
        assert!(matches!(
            parse_seed_list("9..=3"),
            Err(SeedListError::Backwards { first: 9, last: 3 })
        ));
        assert!(matches!(
            parse_seed_list("homework,2"),
            Err(SeedListError::Duplicate { seed: 2 })
        ));
        assert!(matches!(
            parse_seed_list("0..=18446744073709551615"),
            Err(SeedListError::TooMany { .. })
        ));
    }

    #[test]
    fn target_needs_both_the_mean_and_the_worst_bin() {
        // Five bins of mean 2.6, the worst at 4: the mean misses the target.
        let (mean, worst) = mean_and_worst([1, 4, 1, 3, 4].into_iter());
        assert!((mean - 2.6).abs() < 1e-12);
        assert_eq!(worst, 4);
        assert!(!meets_target(mean, worst));
        // Mean 1.8 but one bin at 9: not met.
        let (mean, worst) = mean_and_worst([0, 0, 0, 0, 9].into_iter());
        assert!(!meets_target(mean, worst));
        // Exactly on both limits: met.
        let (mean, worst) = mean_and_worst([2, 2, 3, 1, 2].into_iter());
        assert!((mean - 2.0).abs() < 1e-12 && worst == 3);
        assert!(meets_target(mean, worst));
        // Mean just above 2: not met.
        let (mean, worst) = mean_and_worst([3, 3, 2, 1, 2].into_iter());
        assert!(!meets_target(mean, worst));
    }
}
