//! The WGSL sources and their validation with naga (no GPU needed).

/// The scene shader (colour, linear depth, mask).
pub const SCENE_WGSL: &str = include_str!("../../shaders/scene.wgsl");

/// Every shader the renderer uses, by file name.
pub const ALL: [(&str, &str); 1] = [("scene.wgsl", SCENE_WGSL)];

/// Parses and validates a WGSL source with naga; the error text names the file and the problem.
pub fn validate_wgsl(name: &str, source: &str) -> Result<(), String> {
    let module = naga::front::wgsl::parse_str(source)
        .map_err(|e| format!("{name}: {}", e.emit_to_string(source)))?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .map_err(|e| format!("{name}: {}", e.emit_to_string(source)))?;
    Ok(())
}
