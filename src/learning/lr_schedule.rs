//! ReduceLROnPlateau exactly as PyTorch defines it (mode min, relative threshold, eps floor), the
//! homework's learning-rate rule.

/// PyTorch's `ReduceLROnPlateau(optimizer, patience, factor)` with its defaults: `threshold = 1e-4`
/// (relative), `cooldown = 0`, `min_lr = 0`, `eps = 1e-8`.
#[derive(Debug, Clone)]
pub struct ReduceLrOnPlateau {
    pub factor: f64,
    pub patience: usize,
    pub threshold: f64,
    pub eps: f64,
    best: f64,
    bad_epochs: usize,
}

impl ReduceLrOnPlateau {
    /// The homework's scheduler: patience 3, factor 0.1.
    pub fn homework() -> Self {
        Self::new(3, 0.1)
    }

    pub fn new(patience: usize, factor: f64) -> Self {
        Self {
            factor,
            patience,
            threshold: 1e-4,
            eps: 1e-8,
            best: f64::INFINITY,
            bad_epochs: 0,
        }
    }

    /// Takes one epoch's metric and the current rate; returns the rate for the next epoch.
    pub fn step(&mut self, metric: f64, learning_rate: f64) -> f64 {
        // A NaN is never better, like in PyTorch.
        if metric < self.best * (1.0 - self.threshold) {
            self.best = metric;
            self.bad_epochs = 0;
        } else {
            self.bad_epochs += 1;
        }
        if self.bad_epochs > self.patience {
            self.bad_epochs = 0;
            let reduced = learning_rate * self.factor;
            // Changes smaller than eps are ignored (the rate stops near 1e-8 from 1e-3).
            if learning_rate - reduced > self.eps {
                return reduced;
            }
        }
        learning_rate
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rates PyTorch 2.15's `ReduceLROnPlateau(Adam(lr=1e-3), patience=3, factor=0.1)` gave after each
    /// `step(loss)` for these losses (run in a Python venv while writing this module).
    #[test]
    fn matches_pytorch_on_a_recorded_sequence() {
        let mut losses = vec![
            1.0, 0.5, 0.49996, 0.49995, 0.49999, 0.6, 0.4, 0.4, 0.4, 0.4, 0.4,
        ];
        losses.extend([0.4; 30]);
        let exponents: Vec<i32> = [
            vec![-3; 5],
            vec![-4; 5],
            vec![-5; 4],
            vec![-6; 4],
            vec![-7; 4],
            vec![-8; 19],
        ]
        .concat();
        let mut s = ReduceLrOnPlateau::homework();
        let mut lr = 1e-3;
        for (i, (&loss, &e)) in losses.iter().zip(&exponents).enumerate() {
            lr = s.step(loss, lr);
            let expected = 10f64.powi(e);
            assert!(
                (lr - expected).abs() < 1e-6 * expected,
                "epoch {i}: {lr} vs PyTorch {expected}"
            );
        }
    }

    #[test]
    fn a_nan_counts_as_no_improvement() {
        let mut s = ReduceLrOnPlateau::new(0, 0.5);
        assert_eq!(s.step(1.0, 1.0), 1.0);
        assert_eq!(s.step(f64::NAN, 1.0), 0.5);
    }
}
