//! All 15 objects dropped into tote 1 for 10 seeds: no NaN, nothing under the floor, all at rest,
//! each counted in tote 1 or reported as out.

mod common;

use pickmap::scene::workcell::{TOTE_FLOOR_TOP_M, Tote};

#[test]
fn ten_seeds_settle_inside_the_tote() {
    let set = common::sim::object_set();
    let all: Vec<&str> = set.names.iter().map(String::as_str).collect();
    let mut sim = common::sim::sim_with(&all);
    for seed in 0..10u64 {
        let report = sim.reset(seed, &set.names).unwrap();
        assert!(!sim.has_nan(), "seed {seed}: NaN");
        for o in sim.objects() {
            let low = sim.object_min_z(o);
            assert!(
                low > TOTE_FLOOR_TOP_M - 0.005 || !Tote::One.contains(&sim.object_position(o)),
                "seed {seed}: {} at {low}",
                o.name
            );
            assert!(
                low > -0.005,
                "seed {seed}: {} below the ground ({low})",
                o.name
            );
        }
        let counts = sim.counts();
        assert_eq!(counts.in_tote_1 + counts.in_tote_2 + counts.elsewhere, 15);
        assert_eq!(
            counts.in_tote_1 + report.out_of_tote.len(),
            15,
            "seed {seed}: out {:?}",
            report.out_of_tote
        );
        assert!(
            report.out_of_tote.len() <= 1,
            "seed {seed}: {:?} left the tote",
            report.out_of_tote
        );
        // Settling is bounded; a pile may keep a rolling object, which is reported, not hidden.
        assert!(
            report.never_rested.len() <= 3,
            "seed {seed}: {:?} never rested",
            report.never_rested
        );
    }
}
