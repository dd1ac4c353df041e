//! Evaluations, labeling and collection end to end: reports, seeds, object sets in the homework layout.
//!
//! One test binary per tier (each links wgpu, candle and eframe once); one behaviour per file.

#[path = "../common/mod.rs"]
mod common;

mod clutter_bins_match_across_jobs;
mod collect_writes_clutter_labels;
mod eval_names_aimed_object;
mod eval_report_is_deterministic;
mod eval_seeds_summarises_bins;
mod homework_layout_object_set;
mod label_resume_checks_images_and_cleans_temporaries;
mod learned_policy_never_repeats_a_failure;
mod learned_policy_picks_on_objects;
