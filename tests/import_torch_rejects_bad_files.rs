//! import-torch: a file that is not a PyTorch checkpoint, or one without the MiniUNet's tensors, is a
//! clear error naming the file.

mod common;

use pickmap::model::ModelKind;
use pickmap::model::checkpoint::import_torch;

#[test]
fn garbage_and_missing_files_name_the_file() {
    let dir = common::temp_dir("import-torch");
    let garbage = dir.path().join("garbage.ckpt");
    std::fs::write(&garbage, b"this is not a zip archive").unwrap();
    let err = import_torch(&garbage, &ModelKind::Affordance.param_specs()).unwrap_err();
    assert!(err.to_string().contains("garbage.ckpt"), "{err}");
    let missing = dir.path().join("missing.ckpt");
    let err = import_torch(&missing, &ModelKind::Affordance.param_specs()).unwrap_err();
    assert!(err.to_string().contains("missing.ckpt"), "{err}");
}
