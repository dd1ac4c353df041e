//! The command line as a user runs it: the built binary on fresh folders, its outputs and error messages.
//!
//! One test binary per tier (each links wgpu, candle and eframe once); one behaviour per file.

#[path = "../common/mod.rs"]
mod common;

mod cli_bench_clutter_rejects_bad_input;
mod cli_bench_compare_pairs_two_runs;
mod cli_error_messages_are_precise;
mod cli_label_writes_homework_labels;
mod cli_physics_overrides;
mod cli_rejects_empty_counts_and_bad_rates;
mod cli_render_writes_observation;
mod improve_runs_resumes_and_keeps_the_validated_model;
mod pipeline_quick_runs_end_to_end;
