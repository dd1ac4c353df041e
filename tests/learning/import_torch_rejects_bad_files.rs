//! import-torch: a file that is not a PyTorch checkpoint, or one without the MiniUNet's tensors, is a
//! clear error naming the file.

use crate::common;

use pickmap::learning::model::ModelKind;
use pickmap::learning::model::checkpoint::import_torch;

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

/// A zip in PyTorch's layout whose pickle is `depth` empty lists, each appended to the one before.
fn nested_list_checkpoint(path: &std::path::Path, depth: u32) {
    let mut pickle = vec![0x80, 2];
    for k in 0..depth {
        pickle.push(b']');
        pickle.push(b'r');
        pickle.extend(k.to_le_bytes());
    }
    pickle.extend(std::iter::repeat_n(b'a', depth.saturating_sub(1) as usize));
    pickle.push(b'.');
    let mut zip = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    let options =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    zip.start_file("archive/data.pkl", options).unwrap();
    std::io::Write::write_all(&mut zip, &pickle).unwrap();
    zip.finish().unwrap();
}

#[test]
fn a_pickle_nested_two_hundred_thousand_deep_is_an_error_not_an_abort() {
    let dir = common::temp_dir("import-torch-deep");
    let deep = dir.path().join("deep.pth");
    nested_list_checkpoint(&deep, 200_000);
    let err = import_torch(&deep, &ModelKind::Affordance.param_specs())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("deep.pth") && err.contains("nests 200000"),
        "{err}"
    );
    // A shallow one gets as far as candle's own checks.
    let shallow = dir.path().join("shallow.pth");
    nested_list_checkpoint(&shallow, 3);
    let err = import_torch(&shallow, &ModelKind::Affordance.param_specs())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("shallow.pth") && !err.contains("nests"),
        "{err}"
    );
}

#[test]
fn a_damaged_storage_record_is_named_as_damaged() {
    use std::io::{Read, Write};
    let dir = common::temp_dir("import-torch-damaged");
    let fixture = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/torch/mini_unet.ckpt");
    let damaged = dir.path().join("damaged.ckpt");
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&fixture).unwrap()).unwrap();
    let mut out = zip::ZipWriter::new(std::fs::File::create(&damaged).unwrap());
    let options =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    let mut cut = String::new();
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).unwrap();
        let name = entry.name().unwrap().into_owned();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).unwrap();
        if name.ends_with("/data/5") {
            bytes.truncate(bytes.len() / 2);
            cut = name.clone();
        }
        out.start_file(name, options).unwrap();
        out.write_all(&bytes).unwrap();
    }
    out.finish().unwrap();
    assert!(!cut.is_empty(), "the fixture has no storage record data/5");
    let err = import_torch(&damaged, &ModelKind::Affordance.param_specs())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("damaged.ckpt") && err.contains("storage record") && err.contains("damaged"),
        "{err}"
    );
    assert!(!err.contains("another model"), "{err}");
}
