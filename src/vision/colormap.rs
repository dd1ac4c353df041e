//! Colour maps for depth and heat maps (viridis) and a categorical palette for masks.

/// Viridis colour of `t` in [0, 1] (clamped; NaN maps to black).
pub fn viridis(t: f64) -> [u8; 3] {
    if t.is_nan() {
        return [0, 0, 0];
    }
    let c = colorous::VIRIDIS.eval_continuous(t.clamp(0.0, 1.0));
    [c.r, c.g, c.b]
}

/// The largest finite value of a set of heat maps (at least a small positive floor): the colour
/// scale's top, so maps whose peaks are 0.2 are not near-uniform purple, and maps drawn with the
/// same top stay comparable.
pub fn strip_maximum(heatmaps: &[Vec<f32>]) -> f32 {
    (heatmaps.iter().flatten())
        .copied()
        .filter(|v| v.is_finite())
        .fold(1e-6f32, f32::max)
}

/// Maps values to viridis between `lo` and `hi` (dark = `lo`).
pub fn viridis_image(values: &[f32], width: u32, height: u32, lo: f32, hi: f32) -> image::RgbImage {
    let span = (hi - lo).max(f32::EPSILON);
    let pixels = values
        .iter()
        .flat_map(|v| viridis(((v - lo) / span) as f64))
        .collect();
    image::RgbImage::from_raw(width, height, pixels).expect("values has width*height entries")
}

/// A distinct colour for each mask id; 0 (background) is black.
pub fn mask_color(id: u32) -> [u8; 3] {
    if id == 0 {
        return [0, 0, 0];
    }
    let c = colorous::TABLEAU10[(id as usize - 1) % colorous::TABLEAU10.len()];
    [c.r, c.g, c.b]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_runs_dark_purple_to_yellow() {
        let lo = viridis(0.0);
        let hi = viridis(1.0);
        assert!(
            lo[2] > lo[1] && (lo[0] as u32 + lo[1] as u32 + lo[2] as u32) < 300,
            "{lo:?}"
        );
        assert!(hi[0] > 200 && hi[1] > 200 && hi[2] < 100, "{hi:?}");
    }
}
