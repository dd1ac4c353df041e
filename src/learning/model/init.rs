//! Seeded parameter initialisation: PyTorch's default uniform bounds, drawn from a ChaCha8 RNG in sorted
//! parameter-name order, so the same seed gives the same weights on any machine.

use std::collections::BTreeMap;

use candle_core::{Device, Tensor};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// How a parameter is initialised: uniform in `[-bound, bound]`.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamSpec {
    pub shape: Vec<usize>,
    pub bound: f64,
}

/// PyTorch's default for conv weights and biases (kaiming uniform with a = sqrt(5)): `1 / sqrt(fan_in)`,
/// where `fan_in` is dimension 1 of the weight times the kernel area (as PyTorch computes it, also for
/// transposed convolutions).
pub fn torch_default_bound(weight_shape: &[usize]) -> f64 {
    let fan_in: usize = weight_shape[1] * weight_shape[2..].iter().product::<usize>();
    1.0 / (fan_in as f64).sqrt()
}

/// Draws every parameter of `specs` in sorted name order from one seeded stream.
pub fn init_params(
    specs: &BTreeMap<String, ParamSpec>,
    seed: u64,
    device: &Device,
) -> candle_core::Result<BTreeMap<String, Tensor>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = BTreeMap::new();
    for (name, spec) in specs {
        let n: usize = spec.shape.iter().product();
        let values: Vec<f32> = (0..n)
            .map(|_| rng.random_range(-spec.bound..=spec.bound) as f32)
            .collect();
        out.insert(
            name.clone(),
            Tensor::from_vec(values, spec.shape.as_slice(), device)?,
        );
    }
    Ok(out)
}
