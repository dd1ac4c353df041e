//! Small helpers shared across domains: background threads, malloc tuning, statistics.

pub mod background;
pub mod malloc_tuning;
pub mod stats;
