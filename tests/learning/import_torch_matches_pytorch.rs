//! A checkpoint written by PyTorch for the homework MiniUNet (tests/fixtures/torch, made by
//! benches/make_torch_fixture.py) imports one to one: candle's logits on the fixed input equal
//! PyTorch's within 1e-4.

use candle_core::{Device, Tensor};
use pickmap::learning::model::checkpoint::{assign, import_torch};
use pickmap::learning::model::{ModelKind, Net};

#[test]
fn imported_weights_reproduce_pytorch_logits() {
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/torch");
    let tensors = import_torch(
        &dir.join("mini_unet.ckpt"),
        &ModelKind::Affordance.param_specs(),
    )
    .expect("the homework checkpoint imports");
    assert_eq!(tensors.len(), 16);
    let (net, varmap) = Net::new_seeded(ModelKind::Affordance, 0, &Device::Cpu).unwrap();
    assign(&varmap, &tensors).unwrap();
    let Net::Affordance(model) = net else {
        unreachable!()
    };
    let x: Vec<f32> = (0..3 * 32 * 32)
        .map(|i| (0.37 * i as f64).rem_euclid(1.0) as f32)
        .collect();
    let x = Tensor::from_vec(x, (1, 3, 32, 32), &Device::Cpu).unwrap();
    let ours = model
        .forward_fast(&x)
        .unwrap()
        .flatten_all()
        .unwrap()
        .to_vec1::<f32>()
        .unwrap();
    let bytes = std::fs::read(dir.join("mini_unet_logits_32.f32")).unwrap();
    let theirs: Vec<f32> = bytes
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    assert_eq!(ours.len(), theirs.len());
    let worst = ours
        .iter()
        .zip(&theirs)
        .map(|(a, b)| (a - b).abs())
        .fold(0f32, f32::max);
    assert!(worst < 1e-4, "largest difference {worst}");
}
