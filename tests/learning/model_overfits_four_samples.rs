//! MiniUNet learns: four small samples are overfitted (loss falls tenfold, each heat map peaks at its target).

use candle_core::{Device, Tensor};
use candle_nn::Optimizer;
use pickmap::learning::model::loss::bce_with_logits;
use pickmap::learning::model::mini_unet::MiniUNet;
use pickmap::vision::gaussian::gaussian_map;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[test]
fn four_samples_are_overfitted() {
    const S: usize = 16;
    let device = Device::Cpu;
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let peaks: Vec<(usize, usize)> = (0..4)
        .map(|_| (rng.random_range(2..S - 2), rng.random_range(2..S - 2)))
        .collect();
    // Each image marks its peak with a bright red dot on a noisy background: learnable from pixels.
    let mut images = Vec::new();
    for &(px, py) in &peaks {
        let mut img = vec![0f32; 3 * S * S];
        for c in 0..3 {
            for i in 0..S * S {
                img[c * S * S + i] = rng.random_range(0.0..0.3);
            }
        }
        img[py * S + px] = 1.0;
        images.extend(img);
    }
    let x = Tensor::from_vec(images, (4, 3, S, S), &device).unwrap();
    let targets: Vec<f32> = peaks
        .iter()
        .flat_map(|&(px, py)| gaussian_map(S as u32, S as u32, (px as f64, py as f64), 1.0))
        .collect();
    let y = Tensor::from_vec(targets, (4, 1, S, S), &device).unwrap();

    let (model, varmap) = MiniUNet::new_seeded(0, &device).unwrap();
    let mut opt = pickmap::learning::model::adam(varmap.all_vars(), 1e-3).unwrap();
    let loss_at = |m: &MiniUNet| {
        bce_with_logits(&m.forward(&x).unwrap(), &y)
            .unwrap()
            .to_scalar::<f32>()
            .unwrap()
    };
    let first = loss_at(&model);
    for _ in 0..150 {
        let loss = bce_with_logits(&model.forward(&x).unwrap(), &y).unwrap();
        opt.backward_step(&loss).unwrap();
    }
    let last = loss_at(&model);
    assert!(last < first / 10.0, "loss {first} -> {last}");
    let out = model
        .forward(&x)
        .unwrap()
        .flatten_from(1)
        .unwrap()
        .argmax(1)
        .unwrap()
        .to_vec1::<u32>()
        .unwrap();
    for (i, &(px, py)) in peaks.iter().enumerate() {
        let (ox, oy) = (out[i] as usize % S, out[i] as usize / S);
        assert!(
            ox.abs_diff(px) <= 1 && oy.abs_diff(py) <= 1,
            "sample {i}: peak at ({ox}, {oy}), target ({px}, {py})"
        );
    }
}
