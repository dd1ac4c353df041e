//! The action-regression baseline: a convolutional encoder of the MiniUNet's shape (`inc.0`,
//! `down1.1`, `down2.1`), pooled two ways over the 32 x 32 map — global average (what is there) and a
//! spatial soft-argmax per channel (where it is, which plain average pooling would throw away) —
//! then an MLP (`fc1`, `fc2`) to 3 outputs with a sigmoid: `(x / 128, y / 128, (a mod 180) / 180)`.

use std::collections::BTreeMap;

use candle_core::{D, Device, Module, Result, Tensor};
use candle_nn::{Conv2d, Conv2dConfig, Linear, VarBuilder, VarMap};

use super::fast_conv::conv3x3_relu;
use super::fast_pool::{max_pool2x2, max_pool2x2_stock_ops};
use super::init::{ParamSpec, init_params, torch_default_bound};

const ENCODER_CHANNELS: usize = 256;
const HIDDEN: usize = 128;

/// (name, weight shape) of every layer; biases are `<name>.bias` with `shape[0]` entries.
fn layers() -> [(&'static str, Vec<usize>); 5] {
    [
        ("inc.0", vec![64, 3, 3, 3]),
        ("down1.1", vec![128, 64, 3, 3]),
        ("down2.1", vec![ENCODER_CHANNELS, 128, 3, 3]),
        ("fc1", vec![HIDDEN, 3 * ENCODER_CHANNELS]),
        ("fc2", vec![3, HIDDEN]),
    ]
}

/// Every parameter name and shape.
pub fn param_specs() -> BTreeMap<String, ParamSpec> {
    let mut specs = BTreeMap::new();
    for (name, shape) in layers() {
        let bound = torch_default_bound(&shape);
        specs.insert(
            format!("{name}.bias"),
            ParamSpec {
                shape: vec![shape[0]],
                bound,
            },
        );
        specs.insert(format!("{name}.weight"), ParamSpec { shape, bound });
    }
    specs
}

pub struct ActionRegression {
    inc: Conv2d,
    down1: Conv2d,
    down2: Conv2d,
    fc1: Linear,
    fc2: Linear,
}

impl ActionRegression {
    /// A model with seeded weights held in `varmap`.
    pub fn new_seeded(seed: u64, device: &Device) -> Result<(Self, VarMap)> {
        let varmap = VarMap::new();
        {
            let mut data = varmap.data().lock().expect("fresh var map");
            for (name, tensor) in init_params(&param_specs(), seed, device)? {
                data.insert(name, candle_core::Var::from_tensor(&tensor)?);
            }
        }
        let vb = VarBuilder::from_varmap(&varmap, candle_core::DType::F32, device);
        Ok((Self::from_varbuilder(vb)?, varmap))
    }

    pub fn from_varbuilder(vb: VarBuilder) -> Result<Self> {
        let same = Conv2dConfig {
            padding: 1,
            ..Default::default()
        };
        Ok(Self {
            inc: candle_nn::conv2d(3, 64, 3, same, vb.pp("inc.0"))?,
            down1: candle_nn::conv2d(64, 128, 3, same, vb.pp("down1.1"))?,
            down2: candle_nn::conv2d(128, ENCODER_CHANNELS, 3, same, vb.pp("down2.1"))?,
            fc1: candle_nn::linear(3 * ENCODER_CHANNELS, HIDDEN, vb.pp("fc1"))?,
            fc2: candle_nn::linear(HIDDEN, 3, vb.pp("fc2"))?,
        })
    }

    /// Outputs in [0, 1] for a batch `N x 3 x H x W` (H, W divisible by 4); `fast` picks the GEMM
    /// convolutions of [`super::fast_conv`] (same function, much faster backward on the CPU).
    pub fn forward(&self, x: &Tensor, fast: bool) -> Result<Tensor> {
        let conv_relu = |layer: &Conv2d, x: &Tensor| -> Result<Tensor> {
            if fast {
                conv3x3_relu(
                    x,
                    layer.weight(),
                    layer.bias().expect("conv layers have biases"),
                )
            } else {
                layer.forward(x)?.relu()
            }
        };
        let pool = |x: &Tensor| {
            if fast {
                max_pool2x2(x)
            } else {
                max_pool2x2_stock_ops(x)
            }
        };
        let x = conv_relu(&self.inc, x)?;
        let x = conv_relu(&self.down1, &pool(&x)?)?;
        let features = conv_relu(&self.down2, &pool(&x)?)?;
        let (n, c, h, w) = features.dims4()?;
        let flat = features.reshape((n, c, h * w))?;
        let mean = flat.mean(D::Minus1)?; // N x C
        // Soft-argmax: the expected (x, y) in [0, 1] of each channel's softmax over the map.
        let weights = candle_nn::ops::softmax_last_dim(&flat)?; // N x C x HW
        let grid = pixel_grid(h, w, x.device())?; // HW x 2
        let where_ = weights.broadcast_matmul(&grid)?.reshape((n, 2 * c))?;
        let pooled = Tensor::cat(&[&mean, &where_], 1)?;
        let hidden = self.fc1.forward(&pooled)?.relu()?;
        candle_nn::ops::sigmoid(&self.fc2.forward(&hidden)?)
    }
}

/// `(x, y)` of each pixel centre, normalised to [0, 1], row-major (`H*W x 2`).
fn pixel_grid(h: usize, w: usize, device: &Device) -> Result<Tensor> {
    let mut data = Vec::with_capacity(h * w * 2);
    for y in 0..h {
        for x in 0..w {
            data.push((x as f32 + 0.5) / w as f32);
            data.push((y as f32 + 0.5) / h as f32);
        }
    }
    Tensor::from_vec(data, (h * w, 2), device)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_outputs_in_the_unit_interval() {
        let (model, _) = ActionRegression::new_seeded(0, &Device::Cpu).unwrap();
        let x = Tensor::rand(0f32, 1.0, (2, 3, 32, 32), &Device::Cpu).unwrap();
        let y = model.forward(&x, true).unwrap();
        assert_eq!(y.dims(), &[2, 3]);
        for v in y.flatten_all().unwrap().to_vec1::<f32>().unwrap() {
            assert!((0.0..=1.0).contains(&v));
        }
    }

    #[test]
    fn fast_and_stock_convolutions_agree() {
        let (model, _) = ActionRegression::new_seeded(1, &Device::Cpu).unwrap();
        let x = Tensor::rand(0f32, 1.0, (1, 3, 16, 16), &Device::Cpu).unwrap();
        let a = model.forward(&x, true).unwrap();
        let b = model.forward(&x, false).unwrap();
        let diff = (a - b).unwrap().abs().unwrap().max_all().unwrap();
        assert!(diff.to_scalar::<f32>().unwrap() < 1e-5);
    }

    #[test]
    fn the_soft_argmax_grid_is_pixel_centres() {
        let g = pixel_grid(2, 4, &Device::Cpu)
            .unwrap()
            .to_vec2::<f32>()
            .unwrap();
        assert_eq!(g[0], vec![0.125, 0.25]);
        assert_eq!(g[7], vec![0.875, 0.75]);
    }
}
