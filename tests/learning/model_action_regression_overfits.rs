//! The action-regression model learns where things are: four images with a dot at different places
//! are overfitted (MSE falls at least tenfold) and the recovered x, y land within 2 px of the dots.

use candle_core::{Device, Tensor};
use candle_nn::Optimizer;
use pickmap::learning::model::action_regression::ActionRegression;
use pickmap::learning::model::loss::mse;

#[test]
fn four_dots_are_regressed() {
    const S: usize = 32;
    let device = Device::Cpu;
    let dots = [
        (6usize, 9usize, 0.1f32),
        (25, 5, 0.4),
        (12, 26, 0.7),
        (27, 22, 0.9),
    ];
    let mut images = vec![0.1f32; 4 * 3 * S * S];
    for (i, &(x, y, _)) in dots.iter().enumerate() {
        for dy in 0..2 {
            for dx in 0..2 {
                images[i * 3 * S * S + (y + dy) * S + x + dx] = 1.0;
            }
        }
    }
    let x = Tensor::from_vec(images, (4, 3, S, S), &device).unwrap();
    let targets: Vec<f32> = dots
        .iter()
        .flat_map(|&(x, y, a)| [(x as f32 + 1.0) / S as f32, (y as f32 + 1.0) / S as f32, a])
        .collect();
    let y = Tensor::from_vec(targets, (4, 3), &device).unwrap();
    let (model, varmap) = ActionRegression::new_seeded(0, &device).unwrap();
    let mut opt = pickmap::learning::model::adam(varmap.all_vars(), 1e-3).unwrap();
    let loss_of = |m: &ActionRegression| {
        mse(&m.forward(&x, true).unwrap(), &y)
            .unwrap()
            .to_scalar::<f32>()
            .unwrap()
    };
    let first = loss_of(&model);
    for _ in 0..300 {
        let loss = mse(&model.forward(&x, true).unwrap(), &y).unwrap();
        opt.backward_step(&loss).unwrap();
    }
    let last = loss_of(&model);
    assert!(last < first / 10.0, "loss {first} -> {last}");
    let out = model.forward(&x, true).unwrap().to_vec2::<f32>().unwrap();
    for (i, &(dx, dy, _)) in dots.iter().enumerate() {
        let (px, py) = (out[i][0] * S as f32, out[i][1] * S as f32);
        assert!(
            (px - (dx as f32 + 1.0)).abs() < 2.0 && (py - (dy as f32 + 1.0)).abs() < 2.0,
            "dot {i}: predicted ({px}, {py}), true ({}, {})",
            dx + 1,
            dy + 1
        );
    }
}
