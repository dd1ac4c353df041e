//! Small helpers shared across domains: background threads, atomic file writes, malloc tuning, statistics.

pub mod background;
pub mod fs;
pub mod malloc_tuning;
pub mod messages;
pub mod parse;
pub mod progress;
pub mod stats;
