//! Benchmarks: the clutter benchmark and the timings of rendering, physics and training.

pub mod clutter;
