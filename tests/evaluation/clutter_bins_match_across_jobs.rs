//! `bench clutter`'s core: every policy sees the same bins, a bin's record is identical whatever the
//! worker count, the summary is made of the bins' own records, and both files are written.

use crate::common;

use pickmap::bench::clutter::{ClutterConfig, ClutterReport, run_clutter};
use pickmap::policy::PolicySpec;
use pickmap::scene::Workcell;
use pickmap::sim::Sim;

fn run(jobs: usize, out: &std::path::Path) -> ClutterReport {
    let set = common::sim::object_set();
    let objects = set.names.clone();
    let models: Vec<_> = objects.iter().map(|n| set.load(n).unwrap()).collect();
    let workcell = Workcell::load(&common::assets()).unwrap();
    let config = ClutterConfig {
        // A learned policy too: its network runs on candle's thread pool, shared by the workers.
        policies: vec![
            PolicySpec::Oracle,
            PolicySpec::Random,
            PolicySpec::parse("affordance_improved", std::path::Path::new("data")).unwrap(),
        ],
        seeds: vec![50_000_000, 50_000_001],
        attempts: 4,
        n_past_actions: 0,
        jobs,
        objects,
        object_set: set.dir.clone(),
        out_dir: out.to_path_buf(),
        command_line: format!("test --jobs {jobs}"),
        physics: Default::default(),
    };
    let device = common::render_device();
    let make_sim = || Sim::new(workcell.clone(), models.clone());
    run_clutter(&config, &device, &make_sim, &|_| {}).unwrap()
}

#[test]
fn bins_are_paired_and_independent_of_the_worker_count() {
    let (one, two) = (
        common::temp_dir("clutter-j1"),
        common::temp_dir("clutter-j2"),
    );
    let serial = run(1, one.path());
    let parallel = run(2, two.path());
    assert_eq!(serial.policies.len(), 3);
    for (a, b) in serial.policies.iter().zip(&parallel.policies) {
        assert_eq!(a.policy, b.policy);
        let seeds: Vec<u64> = a.per_bin.iter().map(|r| r.seed).collect();
        assert_eq!(seeds, serial.seeds, "{} saw other bins", a.policy);
        for (x, y) in a.per_bin.iter().zip(&b.per_bin) {
            assert_eq!(x.outcome(), y.outcome(), "{} seed {}", a.policy, x.seed);
        }
    }
    for p in &serial.policies {
        // Each bin accounts for every object, and the summary is the bins' own numbers.
        for b in &p.per_bin {
            assert_eq!(b.left + b.moved + b.lost, 15, "{b:?}");
            assert!(b.attempts <= 4 && b.successes <= b.attempts && b.arrived <= b.successes);
            let failed: usize = b.failures.values().sum();
            assert_eq!(failed, b.attempts - b.successes, "{b:?}");
            // The attempt log says the same, attempt by attempt.
            let log = &b.attempt_log;
            assert_eq!(log.len(), b.attempts);
            assert_eq!(log.iter().filter(|a| a.success).count(), b.successes);
            assert_eq!(log.iter().filter(|a| a.arrived).count(), b.arrived);
            assert!(
                log.iter().all(|a| a.success != a.reason.is_some()),
                "{log:?}"
            );
            let scored = p.policy == "affordance_improved";
            assert!(log.iter().all(|a| a.score.is_some() == scored), "{log:?}");
            assert!(
                log.iter().all(|a| a.cleared_depth.is_some() == scored),
                "{log:?}"
            );
        }
        assert_eq!(p.per_bin.len(), 2);
        let left: Vec<usize> = p.per_bin.iter().map(|b| b.left).collect();
        let mean = left.iter().sum::<usize>() as f64 / 2.0;
        assert!((p.summary.left_mean - mean).abs() < 1e-12);
        assert_eq!(p.summary.worst, *left.iter().max().unwrap());
        let attempts: usize = p.per_bin.iter().map(|b| b.attempts).sum();
        assert_eq!(p.summary.attempts, attempts);
    }
    // The oracle is far better than random at moving objects in the same bins.
    let (oracle, random) = (&serial.policies[0].summary, &serial.policies[1].summary);
    assert!(
        oracle.successes > random.successes,
        "{oracle:?} vs {random:?}"
    );
    let paired = &serial.paired[0];
    assert_eq!((paired.a.as_str(), paired.b.as_str()), ("oracle", "random"));
    let diff: f64 = (serial.policies[0].per_bin.iter())
        .zip(&serial.policies[1].per_bin)
        .map(|(a, b)| a.left as f64 - b.left as f64)
        .sum::<f64>()
        / 2.0;
    assert!((paired.left_diff_mean - diff).abs() < 1e-12);

    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(one.path().join("clutter.json")).unwrap())
            .unwrap();
    assert_eq!(json["bins"], 2);
    assert_eq!(json["first_seed"], 50_000_000);
    assert_eq!(json["policies"][0]["policy"], "oracle");
    assert_eq!(json["policies"][1]["per_bin"][1]["seed"], 50_000_001);
    for key in [
        "left_mean",
        "left_se",
        "left_ci95",
        "worst",
        "gsr",
        "dr",
        "lost_mean",
        "lost_ci95",
        "transport",
    ] {
        assert!(!json["policies"][0]["summary"][key].is_null(), "{key}");
    }
    assert!(json["paired"][0]["left_diff_ci95"].is_array());
    // Lost objects' interval is exact Poisson over the bins: its upper end is positive even at 0.
    let lost = &json["policies"][0]["summary"];
    let (count, hi) = (
        lost["lost_mean"].as_f64().unwrap() * 2.0,
        lost["lost_ci95"][1].as_f64().unwrap(),
    );
    let table = pickmap::util::stats::poisson_rate_interval(count.round() as usize, 2);
    assert!((hi - table.hi).abs() < 1e-12 && hi > 0.0, "{lost}");
    let md = std::fs::read_to_string(one.path().join("clutter.md")).unwrap();
    assert!(
        md.contains("| oracle |") && md.contains("| random |"),
        "{md}"
    );
}
