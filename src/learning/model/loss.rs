//! Losses. BCE with logits in the stable form `max(x, 0) - x y + log(1 + exp(-|x|))`: candle's own
//! takes the sigmoid first and overflows to NaN/inf at large logits.

use candle_core::{Result, Tensor};

/// Mean binary cross-entropy of `logits` against `targets` (same shape), computed stably.
pub fn bce_with_logits(logits: &Tensor, targets: &Tensor) -> Result<Tensor> {
    elementwise_bce(logits, targets)?.mean_all()
}

/// Binary cross-entropy weighted per element, `mean(w * bce)` over every element (weights 1 give
/// [`bce_with_logits`]), so pixels of weight 0 do not move the model at all.
pub fn weighted_bce_with_logits(
    logits: &Tensor,
    targets: &Tensor,
    weights: &Tensor,
) -> Result<Tensor> {
    (elementwise_bce(logits, targets)? * weights)?.mean_all()
}

fn elementwise_bce(logits: &Tensor, targets: &Tensor) -> Result<Tensor> {
    let positive = logits.relu()?;
    let softplus_neg_abs = (logits.abs()?.neg()?.exp()? + 1.0)?.log()?;
    positive - (logits * targets)? + softplus_neg_abs
}

/// Mean squared error.
pub fn mse(prediction: &Tensor, target: &Tensor) -> Result<Tensor> {
    (prediction - target)?.sqr()?.mean_all()
}

#[cfg(test)]
mod tests {
    use super::*;
    use candle_core::Device;

    fn bce(x: f32, y: f32) -> f32 {
        let d = Device::Cpu;
        let l = bce_with_logits(
            &Tensor::new(&[x], &d).unwrap(),
            &Tensor::new(&[y], &d).unwrap(),
        )
        .unwrap();
        l.to_scalar::<f32>().unwrap()
    }

    #[test]
    fn weights_scale_each_element() {
        let d = Device::Cpu;
        let x = Tensor::new(&[2.0f32, 2.0, 0.0], &d).unwrap();
        let y = Tensor::new(&[1.0f32, 0.0, 1.0], &d).unwrap();
        let w = Tensor::new(&[1.0f32, 0.0, 2.0], &d).unwrap();
        let v = weighted_bce_with_logits(&x, &y, &w)
            .unwrap()
            .to_scalar::<f32>()
            .unwrap();
        // (0.126928 + 0 + 2 ln 2) / 3.
        assert!(
            (v - (0.126_928 + 2.0 * std::f32::consts::LN_2) / 3.0).abs() < 1e-5,
            "{v}"
        );
    }

    #[test]
    fn matches_hand_values_and_survives_large_logits() {
        // x = 0: log 2 whatever the target.
        assert!((bce(0.0, 1.0) - std::f32::consts::LN_2).abs() < 1e-6);
        // x = 2, y = 1: log(1 + e^-2) = 0.126928.
        assert!((bce(2.0, 1.0) - 0.126_928).abs() < 1e-5);
        // x = 2, y = 0: 2 + log(1 + e^-2) = 2.126928.
        assert!((bce(2.0, 0.0) - 2.126_928).abs() < 1e-5);
        // x = -3, y = 0.25: 0.75 + log(1 + e^-3) = 0.798587.
        assert!((bce(-3.0, 0.25) - 0.798_587).abs() < 1e-5);
        for (x, y, expected) in [
            (100.0, 1.0, 0.0),
            (100.0, 0.0, 100.0),
            (-100.0, 0.0, 0.0),
            (-100.0, 1.0, 100.0),
        ] {
            let v = bce(x, y);
            assert!(
                v.is_finite() && (v - expected).abs() < 1e-4,
                "x {x} y {y}: {v}"
            );
        }
    }
}
