//! Attempts, the homework's evaluations, multi-bin summaries, the pipeline and the homework protocol.

pub mod attempt;
pub mod pipeline;
pub mod protocol;
pub mod seeds;
pub mod tasks;
pub mod try_grasp;
