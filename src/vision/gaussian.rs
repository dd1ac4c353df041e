//! Gaussian heat-map targets: peak 1 at a keypoint, `exp(-d^2 / (2 sigma^2))` around it.

/// A `width` x `height` map (row-major) with a Gaussian of `sigma_px` centred at `centre` (sub-pixel).
pub fn gaussian_map(width: u32, height: u32, centre: (f64, f64), sigma_px: f64) -> Vec<f32> {
    let two_s2 = 2.0 * sigma_px * sigma_px;
    let mut out = Vec::with_capacity((width * height) as usize);
    for y in 0..height {
        for x in 0..width {
            let d2 = (x as f64 - centre.0).powi(2) + (y as f64 - centre.1).powi(2);
            out.push((-d2 / two_s2).exp() as f32);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peak_is_one_at_the_keypoint_and_falls_off_by_sigma() {
        let g = gaussian_map(128, 128, (40.0, 70.0), 1.0);
        let at = |x: usize, y: usize| g[y * 128 + x];
        assert_eq!(at(40, 70), 1.0);
        let argmax = (0..g.len()).max_by(|&a, &b| g[a].total_cmp(&g[b])).unwrap();
        assert_eq!((argmax % 128, argmax / 128), (40, 70));
        assert!((at(41, 70) as f64 - (-0.5f64).exp()).abs() < 1e-6);
        assert!(at(45, 70) < 1e-5);
    }
}
