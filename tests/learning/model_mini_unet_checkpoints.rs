//! MiniUNet: seeded weights, bit-identical outputs after a save/load, and clear errors for bad checkpoints.

use crate::common;

use candle_core::{DType, Device, Tensor};
use pickmap::learning::model::ModelError;
use pickmap::learning::model::checkpoint;
use pickmap::learning::model::mini_unet::{MiniUNet, param_specs};

/// A fixed input: a smooth pattern, no RNG involved.
fn input() -> Tensor {
    let values: Vec<f32> = (0..2 * 3 * 16 * 16)
        .map(|i| ((i as f32) * 0.37).sin() * 0.5 + 0.5)
        .collect();
    Tensor::from_vec(values, (2, 3, 16, 16), &Device::Cpu).unwrap()
}

fn weights(varmap: &candle_nn::VarMap) -> Vec<(String, Vec<f32>)> {
    let data = varmap.data().lock().unwrap();
    let mut v: Vec<(String, Vec<f32>)> = data
        .iter()
        .map(|(k, t)| {
            (
                k.clone(),
                t.as_tensor()
                    .flatten_all()
                    .unwrap()
                    .to_vec1::<f32>()
                    .unwrap(),
            )
        })
        .collect();
    v.sort_by(|a, b| a.0.cmp(&b.0));
    v
}

#[test]
fn same_seed_same_weights_and_save_load_is_bit_identical() {
    let (_, a) = MiniUNet::new_seeded(5, &Device::Cpu).unwrap();
    let (_, b) = MiniUNet::new_seeded(5, &Device::Cpu).unwrap();
    let (_, c) = MiniUNet::new_seeded(6, &Device::Cpu).unwrap();
    assert_eq!(weights(&a), weights(&b));
    assert_ne!(weights(&a), weights(&c));

    let (model, varmap) = MiniUNet::new_seeded(5, &Device::Cpu).unwrap();
    let x = input();
    let before = model
        .forward(&x)
        .unwrap()
        .flatten_all()
        .unwrap()
        .to_vec1::<f32>()
        .unwrap();
    let dir = common::temp_dir("ckpt");
    let path = dir.path().join("best.safetensors");
    checkpoint::save(&varmap, &path).unwrap();
    let (reloaded, fresh) = MiniUNet::new_seeded(99, &Device::Cpu).unwrap();
    checkpoint::assign(
        &fresh,
        &checkpoint::load(&path, &param_specs(), &Device::Cpu).unwrap(),
    )
    .unwrap();
    let after = reloaded
        .forward(&x)
        .unwrap()
        .flatten_all()
        .unwrap()
        .to_vec1::<f32>()
        .unwrap();
    assert_eq!(
        before.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        after.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    );
}

#[test]
fn wrong_model_wrong_shape_and_truncated_checkpoints_are_errors_naming_the_file() {
    let dir = common::temp_dir("bad-ckpt");
    let (_, varmap) = MiniUNet::new_seeded(1, &Device::Cpu).unwrap();
    let good = dir.path().join("good.safetensors");
    checkpoint::save(&varmap, &good).unwrap();

    let truncated = dir.path().join("truncated.safetensors");
    let bytes = std::fs::read(&good).unwrap();
    std::fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();
    let err = checkpoint::load(&truncated, &param_specs(), &Device::Cpu).unwrap_err();
    assert!(err.to_string().contains("truncated.safetensors"), "{err}");

    let other = dir.path().join("other.safetensors");
    let mut t = std::collections::HashMap::new();
    t.insert(
        "fc.weight".to_string(),
        Tensor::zeros((3, 4), DType::F32, &Device::Cpu).unwrap(),
    );
    candle_core::safetensors::save(&t, &other).unwrap();
    let err = checkpoint::load(&other, &param_specs(), &Device::Cpu).unwrap_err();
    assert!(
        matches!(err, ModelError::MissingTensor { .. })
            && err.to_string().contains("other.safetensors"),
        "{err}"
    );

    let shaped = dir.path().join("shape.safetensors");
    let mut specs = param_specs();
    specs.get_mut("outc.weight").unwrap().shape = vec![2, 64, 1, 1];
    let err = checkpoint::load(&good, &specs, &Device::Cpu).unwrap_err();
    assert!(matches!(err, ModelError::WrongShape { .. }), "{err}");
    let _ = shaped;

    let missing = dir.path().join("missing.safetensors");
    assert!(
        checkpoint::load(&missing, &param_specs(), &Device::Cpu)
            .unwrap_err()
            .to_string()
            .contains("missing.safetensors")
    );
}
