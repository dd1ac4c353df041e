//! The fast CPU convolutions give the stock candle outputs and parameter gradients (within 1e-5
//! relative), and the Winograd inference path the stock outputs.

use candle_core::{Device, Tensor};
use pickmap::learning::model::fast_conv::{conv3x3, conv3x3_relu};
use pickmap::learning::model::fast_pool::{max_pool2x2, max_pool2x2_stock_ops};
use pickmap::learning::model::fast_upconv::conv_transpose2x2;
use pickmap::learning::model::loss::bce_with_logits;
use pickmap::learning::model::mini_unet::MiniUNet;
use pickmap::learning::model::winograd::{winograd_conv3x3, winograd_conv3x3_relu};

/// Deterministic pseudo-random values in [-1, 1] (no RNG state involved).
fn pattern(n: usize, phase: f32) -> Vec<f32> {
    (0..n)
        .map(|i| ((i as f32 * 0.7311 + phase).sin() * 43758.547).fract() * 2.0 - 1.0)
        .collect()
}

fn tensor(shape: &[usize], phase: f32) -> Tensor {
    Tensor::from_vec(pattern(shape.iter().product(), phase), shape, &Device::Cpu).unwrap()
}

/// max |a - b| / max |b|.
fn relative(a: &Tensor, b: &Tensor) -> f32 {
    let diff = (a - b)
        .unwrap()
        .abs()
        .unwrap()
        .max_all()
        .unwrap()
        .to_scalar::<f32>()
        .unwrap();
    let scale = b
        .abs()
        .unwrap()
        .max_all()
        .unwrap()
        .to_scalar::<f32>()
        .unwrap()
        .max(1e-12);
    diff / scale
}

#[test]
fn single_ops_match_candle() {
    let x = tensor(&[2, 5, 8, 6], 0.1);
    let w = tensor(&[7, 5, 3, 3], 0.2);
    let b = tensor(&[7], 0.3);
    let stock = x
        .conv2d(&w, 1, 1, 1, 1)
        .unwrap()
        .broadcast_add(&b.reshape((1, 7, 1, 1)).unwrap())
        .unwrap();
    assert!(relative(&conv3x3(&x, &w, &b).unwrap(), &stock) < 1e-5);
    let stock_relu = stock.relu().unwrap();
    assert!(relative(&conv3x3_relu(&x, &w, &b).unwrap(), &stock_relu) < 1e-5);
    assert!(relative(&max_pool2x2(&x).unwrap(), &x.max_pool2d(2).unwrap()) < 1e-7);
    let wt = tensor(&[5, 4, 2, 2], 0.4);
    let bt = tensor(&[4], 0.5);
    let stock = x
        .conv_transpose2d(&wt, 0, 0, 2, 1)
        .unwrap()
        .broadcast_add(&bt.reshape((1, 4, 1, 1)).unwrap())
        .unwrap();
    let fast = conv_transpose2x2(&x, &wt, &bt).unwrap();
    assert_eq!(fast.dims(), &[2, 4, 16, 12]);
    assert!(relative(&fast, &stock) < 1e-5);
}

#[test]
fn winograd_convolution_matches_candle_on_even_and_odd_images() {
    // Odd sizes leave half-filled 2x2 tiles at the right and bottom edges; 1 x 40 spans several
    // blocks of tiles in one row.
    for (n, c, o, h, w) in [
        (2, 5, 7, 8, 6),
        (1, 4, 3, 7, 9),
        (3, 16, 9, 1, 40),
        (1, 64, 32, 34, 18),
    ] {
        let phase = (n + c + h) as f32;
        let x = tensor(&[n, c, h, w], phase);
        let weight = tensor(&[o, c, 3, 3], phase + 0.1);
        let bias = tensor(&[o], phase + 0.2);
        let stock = x
            .conv2d(&weight, 1, 1, 1, 1)
            .unwrap()
            .broadcast_add(&bias.reshape((1, o, 1, 1)).unwrap())
            .unwrap();
        let r = relative(&winograd_conv3x3(&x, &weight, &bias).unwrap(), &stock);
        assert!(r < 1e-5, "{n}x{c}x{h}x{w} -> {o}: differs by {r}");
        let r = relative(
            &winograd_conv3x3_relu(&x, &weight, &bias).unwrap(),
            &stock.relu().unwrap(),
        );
        assert!(r < 1e-5, "{n}x{c}x{h}x{w} -> {o} with ReLU: differs by {r}");
    }
}

#[test]
fn winograd_gradients_match_candle() {
    let x = candle_core::Var::from_tensor(&tensor(&[2, 6, 9, 10], 2.1)).unwrap();
    let w = candle_core::Var::from_tensor(&tensor(&[5, 6, 3, 3], 2.2)).unwrap();
    let b = candle_core::Var::from_tensor(&tensor(&[5], 2.3)).unwrap();
    let target = tensor(&[2, 5, 9, 10], 2.4);
    let loss = |out: Tensor| (out - &target).unwrap().sqr().unwrap().sum_all().unwrap();
    let stock = x
        .conv2d(&w, 1, 1, 1, 1)
        .unwrap()
        .broadcast_add(&b.reshape((1, 5, 1, 1)).unwrap())
        .unwrap()
        .relu()
        .unwrap();
    let stock = loss(stock).backward().unwrap();
    let winograd = loss(winograd_conv3x3_relu(&x, &w, &b).unwrap())
        .backward()
        .unwrap();
    for (name, var) in [("x", &x), ("weight", &w), ("bias", &b)] {
        let r = relative(winograd.get(var).unwrap(), stock.get(var).unwrap());
        assert!(r < 1e-5, "{name}: gradients differ by {r}");
    }
}

#[test]
fn mini_unet_outputs_and_every_gradient_match() {
    let (model, varmap) = MiniUNet::new_seeded(3, &Device::Cpu).unwrap();
    let x = tensor(&[2, 3, 16, 16], 0.6).affine(0.5, 0.5).unwrap();
    let y = tensor(&[2, 1, 16, 16], 0.7).affine(0.5, 0.5).unwrap();
    let stock_out = model.forward(&x).unwrap();
    let stock_grads = bce_with_logits(&stock_out, &y).unwrap().backward().unwrap();
    let data = varmap.data().lock().unwrap();
    assert_eq!(data.len(), 16);
    for (path, fast_out) in [
        ("Winograd", model.forward_fast(&x).unwrap()),
        ("im2col", model.forward_im2col(&x).unwrap()),
    ] {
        let r = relative(&fast_out, &stock_out);
        assert!(r < 1e-5, "{path}: outputs differ by {r}");
        let fast_grads = bce_with_logits(&fast_out, &y).unwrap().backward().unwrap();
        for (name, var) in data.iter() {
            let s = stock_grads
                .get(var.as_tensor())
                .unwrap_or_else(|| panic!("no stock gradient for {name}"));
            let f = fast_grads
                .get(var.as_tensor())
                .unwrap_or_else(|| panic!("{path}: no gradient for {name}"));
            let r = relative(f, s);
            assert!(r < 1e-5, "{path}: {name}: gradients differ by {r}");
        }
    }
}

#[test]
fn single_op_gradients_match_candle() {
    // Windows that tie are all zeros after the ReLU, whose gradient is cut there either way.
    let x = candle_core::Var::from_tensor(&tensor(&[2, 5, 8, 6], 0.8)).unwrap();
    let w = candle_core::Var::from_tensor(&tensor(&[7, 5, 3, 3], 0.9)).unwrap();
    let b = candle_core::Var::from_tensor(&tensor(&[7], 1.0)).unwrap();
    let target = tensor(&[2, 7, 4, 3], 1.1);
    let loss = |pooled: Tensor| {
        (pooled - &target)
            .unwrap()
            .sqr()
            .unwrap()
            .sum_all()
            .unwrap()
    };
    let conv = x
        .conv2d(&w, 1, 1, 1, 1)
        .unwrap()
        .broadcast_add(&b.reshape((1, 7, 1, 1)).unwrap())
        .unwrap()
        .relu()
        .unwrap();
    let stock = loss(max_pool2x2_stock_ops(&conv).unwrap())
        .backward()
        .unwrap();
    let fast = loss(max_pool2x2(&conv3x3_relu(&x, &w, &b).unwrap()).unwrap())
        .backward()
        .unwrap();
    for (name, var) in [("x", &x), ("weight", &w), ("bias", &b)] {
        let r = relative(fast.get(var).unwrap(), stock.get(var).unwrap());
        assert!(r < 1e-5, "{name}: gradients differ by {r}");
    }
}

#[test]
fn max_pool_gradient_is_the_hand_computed_one_and_candle_max_pool2d_gets_a_quarter() {
    // One 2x2 window, unique maximum 0.5 at (1, 0); loss (max - 2)^2 has gradient 2 (0.5 - 2) = -3
    // there and 0 elsewhere.
    let x = candle_core::Var::from_tensor(
        &Tensor::from_vec(vec![0.1f32, -0.3, 0.5, 0.2], (1, 1, 2, 2), &Device::Cpu).unwrap(),
    )
    .unwrap();
    let loss = |pooled: Tensor| {
        pooled
            .affine(1.0, -2.0)
            .unwrap()
            .sqr()
            .unwrap()
            .sum_all()
            .unwrap()
    };
    let grad = |g: candle_core::backprop::GradStore| {
        g.get(&x)
            .unwrap()
            .flatten_all()
            .unwrap()
            .to_vec1::<f32>()
            .unwrap()
    };
    let expected = vec![0.0, 0.0, -3.0, 0.0];
    assert_eq!(
        grad(loss(max_pool2x2(&x).unwrap()).backward().unwrap()),
        expected
    );
    assert_eq!(
        grad(loss(max_pool2x2_stock_ops(&x).unwrap()).backward().unwrap()),
        expected
    );
    // candle 0.11's max_pool2d: a quarter of it. If this starts failing, candle was fixed and the
    // stock path could use max_pool2d again.
    assert_eq!(
        grad(loss(x.max_pool2d(2).unwrap()).backward().unwrap()),
        vec![0.0, 0.0, -0.75, 0.0]
    );
}

#[test]
fn fast_gradients_are_bit_identical_on_one_thread_and_on_many() {
    let run = |threads: usize| -> Vec<Vec<u32>> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let (model, varmap) = MiniUNet::new_seeded(5, &Device::Cpu).unwrap();
            let x = tensor(&[4, 3, 16, 16], 1.2).affine(0.5, 0.5).unwrap();
            let y = tensor(&[4, 1, 16, 16], 1.3).affine(0.5, 0.5).unwrap();
            let grads = bce_with_logits(&model.forward_fast(&x).unwrap(), &y)
                .unwrap()
                .backward()
                .unwrap();
            let data = varmap.data().lock().unwrap();
            let mut named: Vec<_> = data.iter().collect();
            named.sort_by(|a, b| a.0.cmp(b.0));
            named
                .into_iter()
                .map(|(_, v)| {
                    grads
                        .get(v.as_tensor())
                        .unwrap()
                        .flatten_all()
                        .unwrap()
                        .to_vec1::<f32>()
                        .unwrap()
                        .iter()
                        .map(|g| g.to_bits())
                        .collect()
                })
                .collect()
        })
    };
    assert!(run(1) == run(3), "gradients depend on the thread count");
}
