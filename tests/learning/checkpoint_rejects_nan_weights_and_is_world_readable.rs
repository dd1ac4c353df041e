//! A checkpoint whose weights are NaN or infinite is an error naming the file and the tensor; a
//! saved checkpoint gets the same permissions as any other file the program writes.

use crate::common;

use candle_core::Device;
use pickmap::learning::model::ModelError;
use pickmap::learning::model::checkpoint;
use pickmap::learning::model::mini_unet::{MiniUNet, param_specs};

#[test]
fn nan_weights_are_an_error_naming_the_file_and_tensor() {
    let dir = common::temp_dir("nan-ckpt");
    let (_, varmap) = MiniUNet::new_seeded(1, &Device::Cpu).unwrap();
    {
        let data = varmap.data().lock().unwrap();
        let var = data.get("outc.weight").unwrap();
        let nan = (var.as_tensor() * f64::NAN).unwrap();
        var.set(&nan).unwrap();
    }
    let path = dir.path().join("diverged.safetensors");
    checkpoint::save(&varmap, &path).unwrap();
    let err = checkpoint::load(&path, &param_specs(), &Device::Cpu).unwrap_err();
    let text = err.to_string();
    assert!(
        matches!(err, ModelError::NotFinite { bad, total, .. } if bad == total && total > 0),
        "{text}"
    );
    assert!(
        text.contains("diverged.safetensors") && text.contains("outc.weight"),
        "{text}"
    );
}

#[cfg(unix)]
#[test]
fn a_saved_checkpoint_has_the_permissions_of_a_plain_new_file() {
    use std::os::unix::fs::PermissionsExt;
    let dir = common::temp_dir("ckpt-mode");
    let (_, varmap) = MiniUNet::new_seeded(1, &Device::Cpu).unwrap();
    let path = dir.path().join("best.safetensors");
    checkpoint::save(&varmap, &path).unwrap();
    let plain = dir.path().join("plain.json");
    std::fs::write(&plain, b"{}").unwrap();
    let mode = |p: &std::path::Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
    assert_eq!(
        format!("{:o}", mode(&path)),
        format!("{:o}", mode(&plain)),
        "best.safetensors against a file written with std::fs::write"
    );
}
