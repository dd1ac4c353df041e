//! Benchmarks: the clutter benchmark (and two of its runs compared) and the timings of rendering,
//! physics and training.

pub mod clutter;
pub mod compare;
pub mod render;
pub mod sim;
pub mod torch_twin;
pub mod train;

use std::path::PathBuf;

/// A timing benchmark could not run.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    #[error(transparent)]
    Scene(#[from] crate::scene::SceneError),
    #[error(transparent)]
    Setup(#[from] crate::scene::setup::SetupError),
    #[error(transparent)]
    Render(#[from] crate::render::RenderError),
    #[error(transparent)]
    Sim(#[from] crate::sim::SimError),
    #[error(transparent)]
    Attempt(#[from] crate::evaluation::attempt::AttemptError),
    #[error(transparent)]
    Candle(#[from] candle_core::Error),
    #[error("the PyTorch twin {script}: {message}")]
    Twin { script: PathBuf, message: String },
}

/// The value at fraction `p` (0 to 1) of sorted `values` (nearest rank); NaN when empty.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        n => sorted[((n - 1) as f64 * p.clamp(0.0, 1.0)).round() as usize],
    }
}

/// The median of `values` (the upper one of an even count); NaN when empty.
pub fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values.get(values.len() / 2).copied().unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_and_medians_by_hand() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(percentile(&v, 0.5), 3.0);
        assert_eq!(percentile(&v, 0.9), 5.0);
        assert_eq!(percentile(&v, 0.1), 1.0);
        assert!(percentile(&[], 0.5).is_nan());
        assert_eq!(median(vec![4.0, 1.0, 3.0, 2.0]), 3.0);
        assert!(median(Vec::new()).is_nan());
    }
}
