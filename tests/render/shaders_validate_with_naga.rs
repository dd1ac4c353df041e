//! Every WGSL shader parses and validates with naga; no GPU needed.

use pickmap::render::shaders::{ALL, validate_wgsl};

#[test]
fn all_shaders_validate() {
    assert!(!ALL.is_empty());
    for (name, source) in ALL {
        validate_wgsl(name, source).unwrap_or_else(|e| panic!("{e}"));
    }
    // Every file in shaders/ is listed, so none escapes validation.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    for entry in std::fs::read_dir(dir).unwrap() {
        let file = entry.unwrap().file_name().into_string().unwrap();
        assert!(
            ALL.iter().any(|(n, _)| *n == file),
            "{file} is not validated"
        );
    }
}

#[test]
fn a_broken_shader_is_reported_with_its_name() {
    let err = validate_wgsl(
        "broken.wgsl",
        "@vertex fn vs() -> @builtin(position) vec4<f32> { return 1.0; }",
    )
    .unwrap_err();
    assert!(err.contains("broken.wgsl"), "{err}");
}
