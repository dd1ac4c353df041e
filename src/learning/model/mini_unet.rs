//! The homework's MiniUNet with its parameter names, so a PyTorch state_dict maps one to one:
//! inc Conv(3->64)+ReLU; down1 MaxPool2+Conv(64->128)+ReLU; down2 MaxPool2+Conv(128->256)+ReLU;
//! upconv1 ConvT(256->128, k2, s2); cat down1; conv1 Conv(256->128)+ReLU; upconv2 ConvT(128->64, k2, s2);
//! cat inc; conv2 Conv(128->64)+ReLU; outc Conv(64->1, 1x1). Input N x 3 x H x W in [0, 1] (N x 4 with the
//! height channel, [`ModelInput::RgbHeight`]: only `inc.0.weight` widens); output logits N x 1 x H x W.
//! The deep variant adds a level (down3, upconv0; see [`DEEP_LAYERS`]) for a wider view.

use std::collections::BTreeMap;

use candle_core::{D, Device, Module, Result, Tensor};
use candle_nn::{Conv2d, Conv2dConfig, ConvTranspose2d, ConvTranspose2dConfig, VarBuilder, VarMap};

use super::init::{ParamSpec, init_params, torch_default_bound};
use super::input::ModelInput;

/// The layer that takes the input image.
pub const FIRST_LAYER: &str = "inc.0";

/// (name, weight shape) of every layer; biases are `<name>.bias` with the output channel count.
const LAYERS: [(&str, [usize; 4], bool); 8] = [
    ("inc.0", [64, 3, 3, 3], false),
    ("down1.1", [128, 64, 3, 3], false),
    ("down2.1", [256, 128, 3, 3], false),
    ("upconv1", [256, 128, 2, 2], true),
    ("conv1.0", [128, 256, 3, 3], false),
    ("upconv2", [128, 64, 2, 2], true),
    ("conv2.0", [64, 128, 3, 3], false),
    ("outc", [1, 64, 1, 1], false),
];

/// The extra level of the deep network: a third pooling and convolution at an eighth of the image,
/// up-convolved and added to the quarter-resolution features, so each output pixel sees 46 px
/// across instead of the homework network's 22 (the open jaw and its fingers span about 40 px at
/// the tote floor; the 0.1 m potted meat can 27 px).
const DEEP_LAYERS: [(&str, [usize; 4], bool); 2] = [
    ("down3.1", [256, 256, 3, 3], false),
    ("upconv0", [256, 256, 2, 2], true),
];

/// A parameter that only the deep network has (how a checkpoint says which network it is).
pub const DEEP_LAYER: &str = "down3.1";

/// Every parameter name and shape (the PyTorch state_dict keys) of the homework's RGB network.
pub fn param_specs() -> BTreeMap<String, ParamSpec> {
    param_specs_for(ModelInput::Rgb)
}

/// Every parameter name and shape of the network that sees `input`.
pub fn param_specs_for(input: ModelInput) -> BTreeMap<String, ParamSpec> {
    param_specs_of(input, false)
}

/// Every parameter name and shape of the network that sees `input`, with the extra level if `deep`.
pub fn param_specs_of(input: ModelInput, deep: bool) -> BTreeMap<String, ParamSpec> {
    let mut specs = BTreeMap::new();
    let extra = if deep { &DEEP_LAYERS[..] } else { &[] };
    for &(name, mut shape, transposed) in LAYERS.iter().chain(extra) {
        if name == FIRST_LAYER {
            shape[1] = input.channels();
        }
        let bound = torch_default_bound(&shape);
        let out_channels = if transposed { shape[1] } else { shape[0] };
        specs.insert(
            format!("{name}.weight"),
            ParamSpec {
                shape: shape.to_vec(),
                bound,
            },
        );
        specs.insert(
            format!("{name}.bias"),
            ParamSpec {
                shape: vec![out_channels],
                bound,
            },
        );
    }
    specs
}

pub struct MiniUNet {
    input: ModelInput,
    inc: Conv2d,
    down1: Conv2d,
    down2: Conv2d,
    upconv1: ConvTranspose2d,
    conv1: Conv2d,
    upconv2: ConvTranspose2d,
    conv2: Conv2d,
    outc: Conv2d,
    /// The deep network's extra level (down3, upconv0); None in the homework's.
    deep: Option<(Conv2d, ConvTranspose2d)>,
}

impl MiniUNet {
    /// The homework's RGB model with seeded weights, its parameters held in `varmap` (for the
    /// optimiser and checkpoints).
    pub fn new_seeded(seed: u64, device: &Device) -> Result<(Self, VarMap)> {
        Self::new_seeded_for(ModelInput::Rgb, seed, device)
    }

    /// [`MiniUNet::new_seeded`] for a network that sees `input`.
    pub fn new_seeded_for(input: ModelInput, seed: u64, device: &Device) -> Result<(Self, VarMap)> {
        Self::new_seeded_of(input, false, seed, device)
    }

    /// [`MiniUNet::new_seeded_for`], with the extra level if `deep`.
    pub fn new_seeded_of(
        input: ModelInput,
        deep: bool,
        seed: u64,
        device: &Device,
    ) -> Result<(Self, VarMap)> {
        let varmap = VarMap::new();
        {
            let mut data = varmap.data().lock().expect("fresh var map");
            for (name, tensor) in init_params(&param_specs_of(input, deep), seed, device)? {
                data.insert(name, candle_core::Var::from_tensor(&tensor)?);
            }
        }
        let model = Self::from_varbuilder_of(
            input,
            deep,
            VarBuilder::from_varmap(&varmap, candle_core::DType::F32, device),
        )?;
        Ok((model, varmap))
    }

    /// Builds the RGB layers from existing parameters (all of [`param_specs`] must be present).
    pub fn from_varbuilder(vb: VarBuilder) -> Result<Self> {
        Self::from_varbuilder_for(ModelInput::Rgb, vb)
    }

    /// What the network sees.
    pub fn input(&self) -> ModelInput {
        self.input
    }

    /// Whether this is the deep network (an extra level, a wider view).
    pub fn is_deep(&self) -> bool {
        self.deep.is_some()
    }

    /// Builds the layers of the network that sees `input` from existing parameters.
    pub fn from_varbuilder_for(input: ModelInput, vb: VarBuilder) -> Result<Self> {
        Self::from_varbuilder_of(input, false, vb)
    }

    /// [`MiniUNet::from_varbuilder_for`], with the extra level if `deep`.
    pub fn from_varbuilder_of(input: ModelInput, deep: bool, vb: VarBuilder) -> Result<Self> {
        let same = Conv2dConfig {
            padding: 1,
            ..Default::default()
        };
        let up = ConvTranspose2dConfig {
            stride: 2,
            ..Default::default()
        };
        Ok(Self {
            input,
            inc: candle_nn::conv2d(input.channels(), 64, 3, same, vb.pp(FIRST_LAYER))?,
            down1: candle_nn::conv2d(64, 128, 3, same, vb.pp("down1.1"))?,
            down2: candle_nn::conv2d(128, 256, 3, same, vb.pp("down2.1"))?,
            upconv1: candle_nn::conv_transpose2d(256, 128, 2, up, vb.pp("upconv1"))?,
            conv1: candle_nn::conv2d(256, 128, 3, same, vb.pp("conv1.0"))?,
            upconv2: candle_nn::conv_transpose2d(128, 64, 2, up, vb.pp("upconv2"))?,
            conv2: candle_nn::conv2d(128, 64, 3, same, vb.pp("conv2.0"))?,
            outc: candle_nn::conv2d(64, 1, 1, Default::default(), vb.pp("outc"))?,
            deep: match deep {
                true => Some((
                    candle_nn::conv2d(256, 256, 3, same, vb.pp(DEEP_LAYER))?,
                    candle_nn::conv_transpose2d(256, 256, 2, up, vb.pp("upconv0"))?,
                )),
                false => None,
            },
        })
    }

    /// Logits for a batch `N x 3 x H x W` (H, W divisible by 4), through candle's stock ops (max
    /// pooling built from reshapes: `Tensor::max_pool2d`'s gradient is wrong, see [`super::fast_pool`]).
    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        use super::fast_pool::max_pool2x2_stock_ops as pool;
        let x_inc = self.inc.forward(x)?.relu()?;
        let x_down1 = self.down1.forward(&pool(&x_inc)?)?.relu()?;
        let mut x_down2 = self.down2.forward(&pool(&x_down1)?)?.relu()?;
        if let Some((down3, upconv0)) = &self.deep {
            let x_down3 = down3.forward(&pool(&x_down2)?)?.relu()?;
            x_down2 = (x_down2 + upconv0.forward(&x_down3)?)?;
        }
        let x_up1 = self.upconv1.forward(&x_down2)?;
        let x_conv1 = self
            .conv1
            .forward(&Tensor::cat(&[&x_up1, &x_down1], D::Minus(3))?)?
            .relu()?;
        let x_up2 = self.upconv2.forward(&x_conv1)?;
        let x_conv2 = self
            .conv2
            .forward(&Tensor::cat(&[&x_up2, &x_inc], D::Minus(3))?)?
            .relu()?;
        self.outc.forward(&x_conv2)
    }

    /// The same function as [`MiniUNet::forward`] through the fast CPU ops, for training and
    /// inference: the 3x3 layers with 64 or more input channels by Winograd F(4x4, 3x3)
    /// ([`super::winograd`]), the first layer by im2col ([`super::fast_conv`]), the up-convolutions
    /// by [`super::fast_upconv`].
    pub fn forward_fast(&self, x: &Tensor) -> Result<Tensor> {
        use super::winograd::winograd_conv3x3_relu;
        // Three input channels: the transforms would cost more than the 27-long im2col GEMM.
        self.forward_with(x, super::fast_conv::conv3x3_relu, winograd_conv3x3_relu)
    }

    /// [`MiniUNet::forward_fast`] with every 3x3 layer by im2col: the reference the Winograd path is
    /// measured against (`bench train`).
    pub fn forward_im2col(&self, x: &Tensor) -> Result<Tensor> {
        use super::fast_conv::conv3x3_relu;
        self.forward_with(x, conv3x3_relu, conv3x3_relu)
    }

    /// The network with `first` for the 3-channel input layer and `wide` for the other 3x3 layers.
    fn forward_with(
        &self,
        x: &Tensor,
        first: fn(&Tensor, &Tensor, &Tensor) -> Result<Tensor>,
        wide: fn(&Tensor, &Tensor, &Tensor) -> Result<Tensor>,
    ) -> Result<Tensor> {
        use super::fast_pool::max_pool2x2;
        use super::fast_upconv::conv_transpose2x2;
        let bias = |layer: &Conv2d| layer.bias().cloned().expect("conv layers have biases");
        let conv = |f: fn(&Tensor, &Tensor, &Tensor) -> Result<Tensor>,
                    layer: &Conv2d,
                    x: &Tensor| { f(x, layer.weight(), &bias(layer)) };
        let up = |layer: &ConvTranspose2d, x: &Tensor| {
            conv_transpose2x2(
                x,
                layer.weight(),
                layer.bias().expect("conv layers have biases"),
            )
        };
        let x_inc = conv(first, &self.inc, x)?;
        let x_down1 = conv(wide, &self.down1, &max_pool2x2(&x_inc)?)?;
        let mut x_down2 = conv(wide, &self.down2, &max_pool2x2(&x_down1)?)?;
        if let Some((down3, upconv0)) = &self.deep {
            let x_down3 = conv(wide, down3, &max_pool2x2(&x_down2)?)?;
            x_down2 = (x_down2 + up(upconv0, &x_down3)?)?;
        }
        let x_up1 = up(&self.upconv1, &x_down2)?;
        let x_conv1 = conv(
            wide,
            &self.conv1,
            &Tensor::cat(&[&x_up1, &x_down1], D::Minus(3))?,
        )?;
        let x_up2 = up(&self.upconv2, &x_conv1)?;
        let x_conv2 = conv(
            wide,
            &self.conv2,
            &Tensor::cat(&[&x_up2, &x_inc], D::Minus(3))?,
        )?;
        // The 1x1 output layer is already a plain matmul in candle.
        self.outc.forward(&x_conv2)
    }
}

/// 8-bit images (RGB, or RGB plus height) as a float batch `N x C x H x W` in [0, 1].
pub fn images_to_tensor<P: image::Pixel<Subpixel = u8>>(
    images: &[&image::ImageBuffer<P, Vec<u8>>],
    device: &Device,
) -> Result<Tensor> {
    let channels = P::CHANNEL_COUNT as usize;
    let (w, h) = images.first().map(|i| i.dimensions()).unwrap_or((0, 0));
    let mut data = Vec::with_capacity(images.len() * channels * (w * h) as usize);
    for img in images {
        for c in 0..channels {
            data.extend(img.pixels().map(|p| p.channels()[c] as f32 / 255.0));
        }
    }
    Tensor::from_vec(
        data,
        (images.len(), channels, h as usize, w as usize),
        device,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_follow_the_homework_state_dict() {
        let specs = param_specs();
        assert_eq!(specs.len(), 16);
        for name in [
            "inc.0.weight",
            "down1.1.weight",
            "down2.1.bias",
            "upconv1.weight",
            "conv1.0.weight",
            "upconv2.bias",
            "conv2.0.weight",
            "outc.weight",
        ] {
            assert!(specs.contains_key(name), "{name}");
        }
        assert_eq!(specs["upconv1.weight"].shape, vec![256, 128, 2, 2]);
        assert_eq!(specs["upconv1.bias"].shape, vec![128]);
        let params: usize = specs
            .values()
            .map(|s| s.shape.iter().product::<usize>())
            .sum();
        // 1792 + 73856 + 295168 + 131200 + 295040 + 32832 + 73792 + 65 parameters.
        assert_eq!(params, 903_745);
    }

    /// The output at `(32, 32)` of a 64 x 64 input, and the same with one pixel of row 32 raised.
    fn centre_with_and_without(model: &MiniUNet, raised_x: usize) -> (f32, f32) {
        let dev = Device::Cpu;
        let zeros = Tensor::zeros((1, 3, 64, 64), candle_core::DType::F32, &dev).unwrap();
        let mut pixels = vec![0f32; 3 * 64 * 64];
        for c in 0..3 {
            pixels[c * 64 * 64 + 32 * 64 + raised_x] = 1.0;
        }
        let raised = Tensor::from_vec(pixels, (1, 3, 64, 64), &dev).unwrap();
        let at = |x: &Tensor| {
            let out = model.forward(x).unwrap();
            out.get(0)
                .unwrap()
                .get(0)
                .unwrap()
                .get(32)
                .unwrap()
                .get(32)
                .unwrap()
                .to_scalar::<f32>()
                .unwrap()
        };
        (at(&zeros), at(&raised))
    }

    #[test]
    fn the_deep_network_sees_twice_as_far() -> Result<()> {
        // By hand, for output pixel 32 (layer by layer, each 3x3 one pixel of its resolution to
        // either side, each pooling and up-convolution rounding down): the homework network sees
        // input pixels 21..=42, the deep one 9..=54.
        let (homework, _) = MiniUNet::new_seeded(0, &Device::Cpu)?;
        let (deep, _) = MiniUNet::new_seeded_of(ModelInput::Rgb, true, 0, &Device::Cpu)?;
        assert!(!homework.is_deep() && deep.is_deep());
        let cases = [(&homework, [21, 42], [20, 43]), (&deep, [12, 52], [8, 55])];
        for (model, seen, unseen) in cases {
            for (x, sees) in seen
                .map(|x| (x, true))
                .into_iter()
                .chain(unseen.map(|x| (x, false)))
            {
                let (a, b) = centre_with_and_without(model, x);
                assert_eq!(a != b, sees, "deep {}: pixel {x}", model.is_deep());
            }
        }
        let specs = param_specs_of(ModelInput::RgbHeight, true);
        assert_eq!(specs.len(), 20);
        assert_eq!(specs["upconv0.weight"].shape, vec![256, 256, 2, 2]);
        assert_eq!(specs["inc.0.weight"].shape, vec![64, 4, 3, 3]);
        // The fast path computes the same function with the extra level.
        let x = Tensor::rand(0f32, 1f32, (2, 3, 32, 32), &Device::Cpu)?;
        let diff = (deep.forward(&x)? - deep.forward_fast(&x)?)?
            .abs()?
            .max_all()?;
        assert!(
            diff.to_scalar::<f32>()? < 1e-3,
            "fast and stock differ by {diff}"
        );
        Ok(())
    }

    #[test]
    fn output_shape_matches_input() {
        let (model, _) = MiniUNet::new_seeded(0, &Device::Cpu).unwrap();
        let x = Tensor::zeros((2, 3, 16, 24), candle_core::DType::F32, &Device::Cpu).unwrap();
        assert_eq!(model.forward(&x).unwrap().dims(), &[2, 1, 16, 24]);
    }
}
