//! What the clutter benchmark measures, per bin and per policy, and its two files: `clutter.json`
//! and `clutter.md`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::{ClutterConfig, ClutterError};
use crate::evaluation::attempt::AttemptRecord;
use crate::policy::PolicySpec;
use crate::sim::Sim;
use crate::util::fs::{file_hash, write_atomic};
use crate::util::stats::{
    Interval, order_counts, paired_difference, poisson_rate_interval, summarise, wilson_interval,
};

pub const JSON_FILE: &str = "clutter.json";
pub const MARKDOWN_FILE: &str = "clutter.md";

/// Attempts and successes (of one object).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Tally {
    pub attempts: usize,
    pub successes: usize,
}

/// One attempt of a bin, briefly: what a stopping rule tuned after the run, or a look at one bin,
/// needs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttemptBrief {
    /// The object the attempt counts for ([`AttemptRecord::counted_object`]).
    pub object: Option<String>,
    pub success: bool,
    /// Why it failed (failures only).
    pub reason: Option<String>,
    /// The policy's own score of the grasp (the learned policies' affordance, after their
    /// discounts).
    pub score: Option<f32>,
    /// A success whose object landed in tote 2.
    pub arrived: bool,
    /// The learned policies' clearance check ([`crate::policy::Choice::cleared_depth`]).
    pub cleared_depth: Option<bool>,
}

impl AttemptBrief {
    fn of(a: &AttemptRecord) -> Self {
        Self {
            object: a.counted_object().map(str::to_string),
            success: a.success,
            reason: (a.failure_reason.filter(|_| !a.success)).map(|r| r.name().to_string()),
            score: a.affordance,
            arrived: a.arrived_in_tote_2(),
            cleared_depth: a.cleared_depth,
        }
    }
}

/// One bin emptied by one policy.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BinRecord {
    pub seed: u64,
    /// Objects dropped into tote 1.
    pub objects: usize,
    /// Still in tote 1 at the end.
    pub left: usize,
    /// In tote 2 at the end.
    pub moved: usize,
    /// Outside both totes at the end.
    pub lost: usize,
    pub attempts: usize,
    pub successes: usize,
    /// Successful lifts whose object landed in tote 2 when placed.
    pub arrived: usize,
    /// Failed attempts by reason.
    pub failures: BTreeMap<String, usize>,
    /// A success counts for the object lifted, a failure for the object aimed at (attempts aimed at
    /// the background or the tote are left out).
    pub per_object: BTreeMap<String, Tally>,
    pub left_objects: Vec<String>,
    pub lost_objects: Vec<String>,
    /// The policy passed over its first choice because the arm could not make it, in this many
    /// attempts.
    pub attempts_with_skipped_picks: usize,
    /// Every attempt, in order.
    pub attempt_log: Vec<AttemptBrief>,
    pub wall_s: f64,
}

impl BinRecord {
    /// The record of a bin whose attempts were `attempts` and which left `sim` as it is.
    pub fn from_bin(
        seed: u64,
        objects: usize,
        attempts: &[AttemptRecord],
        sim: &Sim,
        wall_s: f64,
    ) -> Self {
        let counts = sim.counts();
        let (left_objects, lost_objects) = sim.names_left_and_lost();
        let mut failures = BTreeMap::new();
        let mut per_object: BTreeMap<String, Tally> = BTreeMap::new();
        for a in attempts {
            if let (false, Some(reason)) = (a.success, a.failure_reason) {
                *failures.entry(reason.name().to_string()).or_default() += 1;
            }
            if let Some(name) = a.counted_object() {
                let t = per_object.entry(name.to_string()).or_default();
                t.attempts += 1;
                t.successes += a.success as usize;
            }
        }
        Self {
            seed,
            objects,
            left: counts.in_tote_1,
            moved: counts.in_tote_2,
            lost: counts.elsewhere,
            attempts: attempts.len(),
            successes: attempts.iter().filter(|a| a.success).count(),
            arrived: attempts.iter().filter(|a| a.arrived_in_tote_2()).count(),
            failures,
            per_object,
            left_objects,
            lost_objects,
            attempts_with_skipped_picks: attempts.iter().filter(|a| a.skipped_picks > 0).count(),
            attempt_log: attempts.iter().map(AttemptBrief::of).collect(),
            wall_s,
        }
    }

    /// The record without its wall time: what must be identical whatever the worker count.
    pub fn outcome(&self) -> Self {
        Self {
            wall_s: 0.0,
            ..self.clone()
        }
    }
}

/// A policy's bins summarised.
#[derive(Debug, Clone, Serialize)]
pub struct PolicySummary {
    pub bins: usize,
    pub left_mean: f64,
    /// Standard error of the mean over bins.
    pub left_se: f64,
    /// Student-t 95 % interval of the mean.
    pub left_ci95: Interval,
    /// Most objects left in one bin.
    pub worst: usize,
    /// Grasp success rate: successes / attempts, over all bins.
    pub gsr: f64,
    /// Wilson 95 % interval of `gsr` (attempts pooled, so it is narrower than the bins' spread).
    pub gsr_ci95: Interval,
    /// Declutter rate: objects moved to tote 2 / objects dropped, over all bins.
    pub dr: f64,
    /// Objects that ended outside both totes, per bin.
    pub lost_mean: f64,
    /// Exact (Garwood) 95 % interval of `lost_mean`: losses are rare, and a few bins say little.
    pub lost_ci95: Interval,
    /// Successful lifts whose object landed in tote 2 / successful lifts.
    pub transport: f64,
    pub attempts: usize,
    pub successes: usize,
    pub attempts_mean: f64,
    pub failures: BTreeMap<String, usize>,
    /// The bins' wall times added up (seconds of one worker).
    pub wall_s: f64,
}

impl PolicySummary {
    pub fn of(per_bin: &[BinRecord]) -> Self {
        let left: Vec<f64> = per_bin.iter().map(|b| b.left as f64).collect();
        let s = summarise(&left);
        let sum = |f: fn(&BinRecord) -> usize| per_bin.iter().map(f).sum::<usize>();
        let (attempts, successes) = (sum(|b| b.attempts), sum(|b| b.successes));
        let mut failures = BTreeMap::new();
        for b in per_bin {
            for (reason, n) in &b.failures {
                *failures.entry(reason.clone()).or_default() += n;
            }
        }
        let bins = per_bin.len().max(1) as f64;
        Self {
            bins: per_bin.len(),
            left_mean: s.mean,
            left_se: s.se,
            left_ci95: s.ci95,
            worst: per_bin.iter().map(|b| b.left).max().unwrap_or(0),
            gsr: successes as f64 / attempts.max(1) as f64,
            gsr_ci95: wilson_interval(successes, attempts),
            dr: sum(|b| b.moved) as f64 / sum(|b| b.objects).max(1) as f64,
            lost_mean: sum(|b| b.lost) as f64 / bins,
            lost_ci95: poisson_rate_interval(sum(|b| b.lost), per_bin.len()),
            transport: sum(|b| b.arrived) as f64 / successes.max(1) as f64,
            attempts,
            successes,
            attempts_mean: attempts as f64 / bins,
            failures,
            wall_s: per_bin.iter().map(|b| b.wall_s).sum(),
        }
    }
}

/// One policy's run.
#[derive(Debug, Clone, Serialize)]
pub struct PolicyResult {
    /// The policy as given on the command line.
    pub policy: String,
    pub checkpoint: Option<PathBuf>,
    /// FNV-1a 64 of the checkpoint file.
    pub checkpoint_hash: Option<String>,
    pub per_bin: Vec<BinRecord>,
    pub summary: PolicySummary,
    /// Over all bins.
    pub per_object: BTreeMap<String, Tally>,
}

impl PolicyResult {
    pub fn new(spec: &PolicySpec, per_bin: Vec<BinRecord>) -> Self {
        let mut per_object: BTreeMap<String, Tally> = BTreeMap::new();
        for b in &per_bin {
            for (name, t) in &b.per_object {
                let all = per_object.entry(name.clone()).or_default();
                all.attempts += t.attempts;
                all.successes += t.successes;
            }
        }
        Self {
            policy: spec.label().to_string(),
            checkpoint: spec.checkpoint().map(Path::to_path_buf),
            checkpoint_hash: spec.checkpoint().and_then(file_hash),
            summary: PolicySummary::of(&per_bin),
            per_bin,
            per_object,
        }
    }
}

/// Objects left by `a` minus objects left by `b`, bin by bin.
#[derive(Debug, Clone, Serialize)]
pub struct PairedDifference {
    pub a: String,
    pub b: String,
    pub left_diff_mean: f64,
    pub left_diff_se: f64,
    pub left_diff_ci95: Interval,
    /// Bins where `a` left fewer, the same, more than `b`.
    pub a_better: usize,
    pub ties: usize,
    pub b_better: usize,
}

impl PairedDifference {
    pub fn of(a: &PolicyResult, b: &PolicyResult) -> Self {
        let left = |r: &PolicyResult| r.per_bin.iter().map(|b| b.left as f64).collect::<Vec<_>>();
        let (la, lb) = (left(a), left(b));
        let d = paired_difference(&la, &lb);
        let (a_better, ties, b_better) = order_counts(&la, &lb);
        Self {
            a: a.policy.clone(),
            b: b.policy.clone(),
            left_diff_mean: d.mean,
            left_diff_se: d.se,
            left_diff_ci95: d.ci95,
            a_better,
            ties,
            b_better,
        }
    }
}

/// `clutter.json`.
#[derive(Debug, Clone, Serialize)]
pub struct ClutterReport {
    pub bins: usize,
    pub first_seed: u64,
    pub seeds: Vec<u64>,
    pub attempts: usize,
    pub n_past_actions: usize,
    pub object_set: String,
    pub objects: Vec<String>,
    pub command_line: String,
    /// The physics recipe the bins ran.
    pub physics: crate::sim::PhysicsParams,
    pub jobs: usize,
    pub wall_s: f64,
    pub policies: Vec<PolicyResult>,
    pub paired: Vec<PairedDifference>,
}

impl ClutterReport {
    pub fn new(
        config: &ClutterConfig,
        policies: Vec<PolicyResult>,
        jobs: usize,
        wall_s: f64,
    ) -> Self {
        let mut paired = Vec::new();
        for i in 0..policies.len() {
            for j in i + 1..policies.len() {
                paired.push(PairedDifference::of(&policies[i], &policies[j]));
            }
        }
        Self {
            bins: config.seeds.len(),
            first_seed: config.seeds.first().copied().unwrap_or(0),
            seeds: config.seeds.clone(),
            attempts: config.attempts,
            n_past_actions: config.n_past_actions,
            object_set: config.object_set.display().to_string(),
            objects: config.objects.clone(),
            command_line: config.command_line.clone(),
            physics: config.physics.clone(),
            jobs,
            wall_s,
            policies,
            paired,
        }
    }

    /// Writes `clutter.json` and `clutter.md` into `dir` (created if missing), each atomically.
    pub fn write(&self, dir: &Path) -> Result<(), ClutterError> {
        crate::util::fs::create_dir_all(dir)?;
        let json = serde_json::to_string_pretty(self).expect("the report serialises");
        write_atomic(&dir.join(JSON_FILE), json.as_bytes())?;
        write_atomic(&dir.join(MARKDOWN_FILE), self.markdown().as_bytes())?;
        Ok(())
    }

    /// The table a person reads.
    pub fn markdown(&self) -> String {
        let seeds = match self.seeds.as_slice() {
            [] => String::new(),
            [one] => format!("seed {one}"),
            [first, .., last]
                if self
                    .seeds
                    .windows(2)
                    .all(|w| w[0].checked_add(1) == Some(w[1])) =>
            {
                format!("seeds {first}..={last}")
            }
            _ => format!(
                "seeds {}",
                (self.seeds.iter().map(u64::to_string))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        };
        let mut s = format!(
            "# Clutter benchmark\n\n{} bins ({seeds}), {} objects each from {}, at most {} attempts, \
             failure suppression K = {}, {} worker(s), {:.0} s wall; physics: {}.\n\n`{}`\n\n",
            self.bins,
            self.objects.len(),
            self.object_set,
            self.attempts,
            self.n_past_actions,
            self.jobs,
            self.wall_s,
            physics_summary(&self.physics),
            self.command_line
        );
        s += "| policy | objects left: mean ± se | 95 % interval | worst | grasp success | declutter | lost per bin [95 %] | transport | attempts per bin |\n";
        s += "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
        for p in &self.policies {
            let m = &p.summary;
            s += &format!(
                "| {} | {:.2} ± {:.2} | {} | {} | {:.1} % {} | {:.1} % | {:.2} {} | {:.1} % | {:.1} |\n",
                p.policy,
                m.left_mean,
                m.left_se,
                m.left_ci95.two_decimals(),
                m.worst,
                100.0 * m.gsr,
                m.gsr_ci95.percent(),
                100.0 * m.dr,
                m.lost_mean,
                m.lost_ci95.two_decimals(),
                100.0 * m.transport,
                m.attempts_mean
            );
        }
        if !self.paired.is_empty() {
            s += "\n## Paired differences of objects left (a - b, same bins)\n\n";
            s += "| a | b | mean ± se | 95 % interval | bins a better / tie / b better |\n";
            s += "| --- | --- | --- | --- | --- |\n";
            for d in &self.paired {
                s += &format!(
                    "| {} | {} | {:+.2} ± {:.2} | {} | {} / {} / {} |\n",
                    d.a,
                    d.b,
                    d.left_diff_mean,
                    d.left_diff_se,
                    d.left_diff_ci95.two_decimals(),
                    d.a_better,
                    d.ties,
                    d.b_better
                );
            }
        }
        s += "\n## Failures by reason (all bins)\n\n";
        for p in &self.policies {
            let reasons: Vec<String> = (p.summary.failures.iter())
                .map(|(r, n)| format!("{r} {n}"))
                .collect();
            s += &format!(
                "- {}: {}\n",
                p.policy,
                if reasons.is_empty() {
                    "none".to_string()
                } else {
                    reasons.join(", ")
                }
            );
        }
        s += "\n## Per object (successes / attempts, all bins)\n\n";
        let names: std::collections::BTreeSet<&String> = self
            .policies
            .iter()
            .flat_map(|p| p.per_object.keys())
            .collect();
        s += &self.policy_columns_header("object");
        for name in names {
            let cells: Vec<String> = (self.policies.iter())
                .map(|p| match p.per_object.get(name) {
                    Some(t) => format!("{}/{}", t.successes, t.attempts),
                    None => "-".into(),
                })
                .collect();
            s += &format!("| {name} | {} |\n", cells.join(" | "));
        }
        s += "\n## Objects left per bin\n\n";
        s += &self.policy_columns_header("seed");
        for (i, seed) in self.seeds.iter().enumerate() {
            let cells: Vec<String> = (self.policies.iter())
                .map(|p| {
                    let b = &p.per_bin[i];
                    format!("{} ({} lost)", b.left, b.lost)
                })
                .collect();
            s += &format!("| {seed} | {} |\n", cells.join(" | "));
        }
        s
    }

    /// The header of a Markdown table with a `first` column and one column per policy.
    fn policy_columns_header(&self, first: &str) -> String {
        let names: Vec<&str> = self.policies.iter().map(|p| p.policy.as_str()).collect();
        format!(
            "| {first} | {} |\n| --- |{}\n",
            names.join(" | "),
            " --- |".repeat(names.len())
        )
    }

    /// A few lines for the terminal.
    pub fn terminal_summary(&self) -> String {
        let mut s = format!(
            "{:<24} {:>16} {:>16} {:>6} {:>7} {:>7} {:>6} {:>9}\n",
            "policy", "left mean ± se", "95 % interval", "worst", "gsr", "dr", "lost", "transport"
        );
        for p in &self.policies {
            let m = &p.summary;
            s += &format!(
                "{:<24} {:>9.2} ± {:<4.2} {:>16} {:>6} {:>6.1}% {:>6.1}% {:>6.2} {:>8.1}%\n",
                p.policy,
                m.left_mean,
                m.left_se,
                m.left_ci95.two_decimals(),
                m.worst,
                100.0 * m.gsr,
                100.0 * m.dr,
                m.lost_mean,
                100.0 * m.transport
            );
        }
        for d in &self.paired {
            s += &format!(
                "{} - {}: {:+.2} objects left (95 % {}; {} bins better, {} ties, {} worse)\n",
                d.a,
                d.b,
                d.left_diff_mean,
                d.left_diff_ci95.two_decimals(),
                d.a_better,
                d.ties,
                d.b_better
            );
        }
        s
    }
}

/// "the shipped recipe", or the fields that differ from it.
fn physics_summary(physics: &crate::sim::PhysicsParams) -> String {
    let overrides = physics.overrides();
    if overrides.is_empty() {
        "the shipped recipe".into()
    } else {
        overrides.join(", ")
    }
}
