//! Training is the homework's, numerically: on the PyTorch-written MiniUNet (tests/fixtures/torch,
//! made by benches/make_torch_fixture.py with PyTorch 2.15), the homework loss against a Gaussian
//! target, every parameter's gradient (fast and stock paths) and the losses over four Adam steps
//! equal what PyTorch computed.

use candle_core::{Device, Tensor, Var};
use candle_nn::Optimizer;
use pickmap::learning::model::checkpoint::{assign, import_torch};
use pickmap::learning::model::loss::bce_with_logits;
use pickmap::learning::model::mini_unet::MiniUNet;
use pickmap::learning::model::{ModelKind, Net};
use serde::Deserialize;
use std::collections::BTreeMap;

#[derive(Deserialize)]
struct GradSummary {
    l2: f64,
    sum: f64,
    indices: Vec<usize>,
    values: Vec<f64>,
}

#[derive(Deserialize)]
struct Reference {
    loss: f64,
    grads: BTreeMap<String, GradSummary>,
    adam_losses: Vec<f64>,
}

fn fixture_dir() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/torch")
}

/// The PyTorch model, its variables by name, and the reference figures.
fn setup() -> (MiniUNet, BTreeMap<String, Var>, Reference) {
    let dir = fixture_dir();
    let specs = ModelKind::Affordance.param_specs();
    let tensors = import_torch(&dir.join("mini_unet.ckpt"), &specs).unwrap();
    let (net, varmap) = Net::new_seeded(ModelKind::Affordance, 0, &Device::Cpu).unwrap();
    assign(&varmap, &tensors).unwrap();
    let Net::Affordance(model) = net else {
        unreachable!()
    };
    let vars = varmap.data().lock().unwrap().clone().into_iter().collect();
    let json = std::fs::read_to_string(dir.join("mini_unet_grads_32.json")).unwrap();
    (model, vars, serde_json::from_str(&json).unwrap())
}

fn input_and_target() -> (Tensor, Tensor) {
    let x: Vec<f32> = (0..3 * 32 * 32)
        .map(|i| (0.37 * i as f64).rem_euclid(1.0) as f32)
        .collect();
    let t: Vec<f32> = (0..32 * 32)
        .map(|i| {
            let (x, y) = ((i % 32) as f64, (i / 32) as f64);
            (-((x - 20.0).powi(2) + (y - 11.0).powi(2)) / 2.0).exp() as f32
        })
        .collect();
    (
        Tensor::from_vec(x, (1, 3, 32, 32), &Device::Cpu).unwrap(),
        Tensor::from_vec(t, (1, 1, 32, 32), &Device::Cpu).unwrap(),
    )
}

fn relative(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale.abs().max(1e-12)
}

#[test]
fn every_gradient_equals_pytorchs() {
    let (model, vars, reference) = setup();
    let (x, t) = input_and_target();
    assert_eq!(reference.grads.len(), 16);
    for fast in [true, false] {
        let logits = match fast {
            true => model.forward_fast(&x).unwrap(),
            false => model.forward(&x).unwrap(),
        };
        let loss = bce_with_logits(&logits, &t).unwrap();
        let value = loss.to_scalar::<f32>().unwrap() as f64;
        assert!(
            relative(value, reference.loss, reference.loss) < 1e-5,
            "loss {value} against PyTorch's {}",
            reference.loss
        );
        let grads = loss.backward().unwrap();
        for (name, theirs) in &reference.grads {
            let ours: Vec<f64> = grads
                .get(vars[name].as_tensor())
                .unwrap_or_else(|| panic!("no gradient for {name}"))
                .flatten_all()
                .unwrap()
                .to_vec1::<f32>()
                .unwrap()
                .into_iter()
                .map(f64::from)
                .collect();
            let l2 = ours.iter().map(|g| g * g).sum::<f64>().sqrt();
            let sum: f64 = ours.iter().sum();
            assert!(
                relative(l2, theirs.l2, theirs.l2) < 1e-5,
                "{name} (fast {fast}): |grad| {l2} against PyTorch's {}",
                theirs.l2
            );
            assert!(
                relative(sum, theirs.sum, theirs.l2) < 1e-5,
                "{name} (fast {fast}): sum {sum} against PyTorch's {}",
                theirs.sum
            );
            for (&i, &v) in theirs.indices.iter().zip(&theirs.values) {
                assert!(
                    relative(ours[i], v, theirs.l2) < 1e-5,
                    "{name} (fast {fast}) [{i}]: {} against PyTorch's {v}",
                    ours[i]
                );
            }
        }
    }
}

#[test]
fn four_adam_steps_follow_pytorchs_losses() {
    let (model, vars, reference) = setup();
    let (x, t) = input_and_target();
    let mut opt = pickmap::learning::model::adam(vars.values().cloned().collect(), 1e-3).unwrap();
    for (step, &theirs) in reference.adam_losses.iter().enumerate() {
        let loss = bce_with_logits(&model.forward_fast(&x).unwrap(), &t).unwrap();
        let ours = loss.to_scalar::<f32>().unwrap() as f64;
        assert!(
            relative(ours, theirs, theirs) < 1e-4,
            "step {step}: loss {ours} against PyTorch's {theirs}"
        );
        opt.backward_step(&loss).unwrap();
    }
}
