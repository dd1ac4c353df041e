//! Two finished clutter runs compared bin by bin (e.g. two physics recipes on the same seeds): objects
//! left as paired differences, objects lost as counts with exact intervals and a test of equal
//! rates, grasp success and transport.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::util::stats::{
    Interval, SampleSummary, equal_rate_p_value, order_counts, paired_difference,
    poisson_rate_interval, wilson_interval,
};

/// A run could not be read or compared.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    #[error("cannot read {path}: {source}")]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path} is not a clutter.json of `bench clutter`: {source}")]
    Parse {
        path: PathBuf,
        source: serde_json::Error,
    },
    #[error("{path} has no policy '{wanted}'; it has: {available}")]
    NoPolicy {
        path: PathBuf,
        wanted: String,
        available: String,
    },
    #[error("{path} has several policies ({available}): name one with --policy")]
    WhichPolicy { path: PathBuf, available: String },
    #[error("{path} holds no policy's bins")]
    NoPolicies { path: PathBuf },
    #[error("{path}, policy '{policy}', seed {seed}: {why}")]
    BadBin {
        path: PathBuf,
        policy: String,
        seed: u64,
        why: String,
    },
    #[error("{path} lists seed {seed} twice for '{policy}'")]
    SeedTwice {
        path: PathBuf,
        policy: String,
        seed: u64,
    },
    #[error("{a} and {b} share no bin (seed): nothing to pair")]
    NoCommonBins { a: PathBuf, b: PathBuf },
}

/// What the comparison reads of a bin.
#[derive(Debug, Clone, Copy, Deserialize)]
pub struct RunBin {
    pub seed: u64,
    /// Objects dropped into tote 1.
    pub objects: usize,
    pub left: usize,
    pub lost: usize,
    pub attempts: usize,
    pub successes: usize,
    pub arrived: usize,
}

impl RunBin {
    /// Why the bin's counts cannot come from a run, if they cannot (they also bound every sum).
    fn inconsistency(&self) -> Option<String> {
        if self.objects > MAX_OBJECTS_PER_BIN {
            Some(format!(
                "{} objects (at most {MAX_OBJECTS_PER_BIN})",
                self.objects
            ))
        } else if self.left + self.lost > self.objects {
            Some(format!(
                "{} left and {} lost of {} objects",
                self.left, self.lost, self.objects
            ))
        } else if self.attempts > MAX_ATTEMPTS_PER_BIN || self.successes > self.attempts {
            Some(format!(
                "{} successes in {} attempts",
                self.successes, self.attempts
            ))
        } else if self.arrived > self.successes {
            Some(format!(
                "{} arrived of {} successes",
                self.arrived, self.successes
            ))
        } else {
            None
        }
    }
}

/// Bounds a bin's counts must keep (far above any real bin), so a corrupted file cannot make the
/// sums or the exact intervals run away.
const MAX_OBJECTS_PER_BIN: usize = 10_000;
const MAX_ATTEMPTS_PER_BIN: usize = 1_000_000;

#[derive(Deserialize)]
struct RunPolicy {
    policy: String,
    per_bin: Vec<RunBin>,
}

#[derive(Deserialize)]
struct RunFile {
    #[serde(default)]
    command_line: String,
    #[serde(default)]
    attempts: usize,
    #[serde(default)]
    object_set: String,
    policies: Vec<RunPolicy>,
}

/// One policy's bins from one `clutter.json`.
#[derive(Debug, Clone)]
pub struct Run {
    pub path: PathBuf,
    pub policy: String,
    pub command_line: String,
    /// The attempt budget of each bin and the object set the run dropped.
    pub attempts: usize,
    pub object_set: String,
    pub bins: BTreeMap<u64, RunBin>,
}

impl Run {
    /// Reads `policy`'s bins from the report at `path` (a `clutter.json`, or the folder holding
    /// one); without `policy` the report must hold exactly one.
    pub fn load(path: &Path, policy: Option<&str>) -> Result<Self, CompareError> {
        let file = match path.is_dir() {
            true => path.join(super::clutter::report::JSON_FILE),
            false => path.to_path_buf(),
        };
        let text = std::fs::read_to_string(&file).map_err(|source| CompareError::Read {
            path: file.clone(),
            source,
        })?;
        let report: RunFile =
            serde_json::from_str(&text).map_err(|source| CompareError::Parse {
                path: file.clone(),
                source,
            })?;
        let available = || {
            let names: Vec<&str> = report.policies.iter().map(|p| p.policy.as_str()).collect();
            names.join(", ")
        };
        let chosen = match policy {
            Some(wanted) => report
                .policies
                .iter()
                .find(|p| p.policy == wanted)
                .ok_or_else(|| CompareError::NoPolicy {
                    path: file.clone(),
                    wanted: wanted.into(),
                    available: available(),
                })?,
            None => match report.policies.as_slice() {
                [] => return Err(CompareError::NoPolicies { path: file.clone() }),
                [only] => only,
                _ => {
                    return Err(CompareError::WhichPolicy {
                        path: file.clone(),
                        available: available(),
                    });
                }
            },
        };
        let mut bins = BTreeMap::new();
        for b in &chosen.per_bin {
            if let Some(why) = b.inconsistency() {
                return Err(CompareError::BadBin {
                    path: file.clone(),
                    policy: chosen.policy.clone(),
                    seed: b.seed,
                    why,
                });
            }
            if bins.insert(b.seed, *b).is_some() {
                return Err(CompareError::SeedTwice {
                    path: file.clone(),
                    policy: chosen.policy.clone(),
                    seed: b.seed,
                });
            }
        }
        Ok(Self {
            path: file,
            policy: chosen.policy.clone(),
            command_line: report.command_line.clone(),
            attempts: report.attempts,
            object_set: report.object_set.clone(),
            bins,
        })
    }
}

/// One side of a comparison over the shared bins.
#[derive(Debug, Clone)]
pub struct Side {
    pub label: String,
    pub command_line: String,
    pub left_mean: f64,
    pub lost: usize,
    /// Exact 95 % interval of the objects lost per bin.
    pub lost_per_bin_ci95: Interval,
    pub successes: usize,
    pub attempts: usize,
    pub gsr_ci95: Interval,
    pub arrived: usize,
}

impl Side {
    fn of(run: &Run, seeds: &[u64]) -> Self {
        let bins: Vec<&RunBin> = seeds.iter().filter_map(|s| run.bins.get(s)).collect();
        let sum = |f: fn(&RunBin) -> usize| bins.iter().map(|b| f(b)).sum::<usize>();
        let n = bins.len().max(1) as f64;
        let lost = sum(|b| b.lost);
        let (successes, attempts) = (sum(|b| b.successes), sum(|b| b.attempts));
        Self {
            label: format!("{} ({})", run.path.display(), run.policy),
            command_line: run.command_line.clone(),
            left_mean: sum(|b| b.left) as f64 / n,
            lost,
            lost_per_bin_ci95: poisson_rate_interval(lost, bins.len()),
            successes,
            attempts,
            gsr_ci95: wilson_interval(successes, attempts),
            arrived: sum(|b| b.arrived),
        }
    }

    fn gsr(&self) -> f64 {
        self.successes as f64 / self.attempts.max(1) as f64
    }

    fn transport(&self) -> f64 {
        self.arrived as f64 / self.successes.max(1) as f64
    }
}

/// Two runs over the bins they share.
#[derive(Debug, Clone)]
pub struct Comparison {
    pub a: Side,
    pub b: Side,
    pub seeds: Vec<u64>,
    /// Objects left by B minus by A, bin by bin.
    pub left_b_minus_a: SampleSummary,
    /// Bins where B left fewer, as many, more than A.
    pub b_fewer: usize,
    pub ties: usize,
    pub b_more: usize,
    /// Two-sided exact p-value that both lose objects at one rate.
    pub lost_p_value: f64,
    /// Seeds only one of the runs has (left out).
    pub unpaired: usize,
    /// What differs between the runs besides the recipe compared: the attempt budget, the object set.
    pub differences: Vec<String>,
}

/// Compares `b` against `a` over the seeds both ran.
pub fn compare(a: &Run, b: &Run) -> Result<Comparison, CompareError> {
    let seeds: Vec<u64> = a
        .bins
        .keys()
        .filter(|s| b.bins.contains_key(s))
        .copied()
        .collect();
    if seeds.is_empty() {
        return Err(CompareError::NoCommonBins {
            a: a.path.clone(),
            b: b.path.clone(),
        });
    }
    let left = |r: &Run| -> Vec<f64> { seeds.iter().map(|s| r.bins[s].left as f64).collect() };
    let (la, lb) = (left(a), left(b));
    let (b_fewer, ties, b_more) = order_counts(&lb, &la);
    let (side_a, side_b) = (Side::of(a, &seeds), Side::of(b, &seeds));
    let mut differences = Vec::new();
    if a.attempts != b.attempts {
        differences.push(format!(
            "attempts per bin: A {}, B {}",
            a.attempts, b.attempts
        ));
    }
    if a.object_set != b.object_set {
        differences.push(format!(
            "object set: A {}, B {}",
            a.object_set, b.object_set
        ));
    }
    Ok(Comparison {
        left_b_minus_a: paired_difference(&lb, &la),
        b_fewer,
        ties,
        b_more,
        lost_p_value: equal_rate_p_value(side_a.lost, side_b.lost),
        unpaired: a.bins.len() + b.bins.len() - 2 * seeds.len(),
        differences,
        a: side_a,
        b: side_b,
        seeds,
    })
}

impl Comparison {
    /// The comparison as a person reads it (markdown).
    pub fn markdown(&self) -> String {
        let n = self.seeds.len();
        let mut out = format!("# B against A over {n} shared bins\n\n");
        for (name, side) in [("A", &self.a), ("B", &self.b)] {
            let _ = writeln!(out, "- {name}: {}", side.label);
            if !side.command_line.is_empty() {
                let _ = writeln!(out, "  `{}`", side.command_line);
            }
        }
        if self.unpaired > 0 {
            let _ = writeln!(
                out,
                "- left out: {} bin(s) that only one run has",
                self.unpaired
            );
        }
        for d in &self.differences {
            let _ = writeln!(out, "- the runs differ in more than the recipe: {d}");
        }
        out.push_str(
            "\n| | objects left | lost (95 % interval a bin) | grasp success | transport |\n",
        );
        out.push_str("| --- | --- | --- | --- | --- |\n");
        for (name, s) in [("A", &self.a), ("B", &self.b)] {
            let _ = writeln!(
                out,
                "| {name} | {:.2} | {} ({:.3} a bin, [{:.3}, {:.3}]) | {:.1} % {} ({}/{}) | {:.1} % ({}/{}) |",
                s.left_mean,
                s.lost,
                s.lost as f64 / n as f64,
                s.lost_per_bin_ci95.lo,
                s.lost_per_bin_ci95.hi,
                100.0 * s.gsr(),
                s.gsr_ci95.percent(),
                s.successes,
                s.attempts,
                100.0 * s.transport(),
                s.arrived,
                s.successes,
            );
        }
        let d = &self.left_b_minus_a;
        let _ = writeln!(
            out,
            "\nObjects left, B - A, paired: {:+.2} ± {:.2} (95 % interval {}); B left fewer in {} bins, as many in {}, more in {}.",
            d.mean,
            d.se,
            d.ci95.two_decimals(),
            self.b_fewer,
            self.ties,
            self.b_more,
        );
        let _ = writeln!(
            out,
            "Objects lost, {} against {}: p = {} that both lose at one rate (exact, two-sided).",
            self.a.lost,
            self.b.lost,
            match self.lost_p_value {
                p if p < 0.001 => "< 0.001".to_string(),
                p => format!("{p:.3}"),
            },
        );
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(name: &str, bins: &[(u64, usize, usize)]) -> Run {
        Run {
            path: PathBuf::from(name),
            policy: "oracle".into(),
            command_line: String::new(),
            attempts: 25,
            object_set: "assets/objects".into(),
            bins: bins
                .iter()
                .map(|&(seed, left, lost)| {
                    let bin = RunBin {
                        seed,
                        objects: 15,
                        left,
                        lost,
                        attempts: 10,
                        successes: 15 - left - lost,
                        arrived: 15 - left - lost,
                    };
                    (seed, bin)
                })
                .collect(),
        }
    }

    #[test]
    fn bins_pair_by_seed_and_the_unshared_are_left_out() {
        let a = run("a", &[(1, 2, 0), (2, 3, 1), (3, 1, 0), (9, 5, 0)]);
        let b = run("b", &[(3, 1, 1), (2, 2, 1), (1, 4, 1), (7, 0, 0)]);
        let c = compare(&a, &b).unwrap();
        assert_eq!(c.seeds, vec![1, 2, 3]);
        assert_eq!(c.unpaired, 2);
        // B - A: +2, -1, 0.
        assert!((c.left_b_minus_a.mean - 1.0 / 3.0).abs() < 1e-12);
        assert_eq!((c.b_fewer, c.ties, c.b_more), (1, 1, 1));
        assert_eq!((c.a.lost, c.b.lost), (1, 3));
        assert!((c.lost_p_value - equal_rate_p_value(1, 3)).abs() < 1e-12);
        assert!((c.a.left_mean - 2.0).abs() < 1e-12);
        assert!(c.markdown().contains("B left fewer in 1 bins"));
        let mut other_set = b.clone();
        other_set.object_set = "meshes".into();
        let differs = compare(&a, &other_set).unwrap().markdown();
        assert!(
            differs.contains("object set: A assets/objects, B meshes"),
            "{differs}"
        );
        let none = run("c", &[(5, 0, 0)]);
        assert!(matches!(
            compare(&a, &none),
            Err(CompareError::NoCommonBins { .. })
        ));
    }

    #[test]
    fn counts_no_run_can_have_are_refused() {
        let bin = |left, lost, successes, arrived| RunBin {
            seed: 1,
            objects: 15,
            left,
            lost,
            attempts: 25,
            successes,
            arrived,
        };
        assert!(bin(2, 1, 12, 12).inconsistency().is_none());
        assert!(bin(15, 1, 0, 0).inconsistency().is_some());
        assert!(bin(0, 0, 26, 0).inconsistency().is_some());
        assert!(bin(0, 0, 12, 13).inconsistency().is_some());
        let huge = RunBin {
            objects: 1 << 40,
            ..bin(0, 0, 0, 0)
        };
        assert!(huge.inconsistency().is_some());
    }
}
