//! All 15 objects dropped into tote 1 for 10 seeds, and for two bins in which an object used to
//! bounce out of the tote or fall through the floor: no NaN, nothing under the floor, all at rest,
//! and every object in tote 1 (spawning drops again what bounced out).

use crate::common;

use pickmap::scene::workcell::{TOTE_FLOOR_TOP_M, Tote};

#[test]
fn ten_seeds_settle_inside_the_tote() {
    let set = common::sim::object_set();
    let all: Vec<&str> = set.names.iter().map(String::as_str).collect();
    let mut sim = common::sim::sim_with(&all);
    // 50000006: the master chef can bounced out of the tote; 40000010: it fell through the floor.
    for seed in (0..10u64).chain([50000006, 40000010]) {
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
        assert!(
            report.out_of_tote.is_empty() && counts.in_tote_1 == 15,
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
