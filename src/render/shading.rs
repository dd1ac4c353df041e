//! The lighting both renderers apply (ambient plus one directional light) and the clear values.
//!
//! `shaders/scene.wgsl` computes the same formula on the GPU; `cpu_renderer` calls [`shade`].

/// Towards the light, world frame (not normalised): from above and a little to the side.
pub const LIGHT_DIR_WORLD: [f64; 3] = [0.4, -0.3, 1.0];
pub const AMBIENT: f32 = 0.45;
pub const DIFFUSE: f32 = 0.55;
/// A pale sky where nothing is drawn (free views), linear RGB.
pub const BACKGROUND_RGB: [f32; 3] = [0.78, 0.82, 0.86];

/// The unit vector towards the light, in f32 as both renderers use it.
pub fn light_dir_world() -> [f32; 3] {
    let [x, y, z] = LIGHT_DIR_WORLD;
    let n = (x * x + y * y + z * z).sqrt();
    [(x / n) as f32, (y / n) as f32, (z / n) as f32]
}

/// Lit colour in [0, 1]: `albedo * (ambient + diffuse * max(n . l, 0))`, clamped; `normal` is unit length.
pub fn shade(albedo_rgb: [f32; 3], normal_world: [f32; 3], light_dir: [f32; 3]) -> [f32; 3] {
    let dot = normal_world[0] * light_dir[0]
        + normal_world[1] * light_dir[1]
        + normal_world[2] * light_dir[2];
    let light = AMBIENT + DIFFUSE * dot.max(0.0);
    albedo_rgb.map(|c| (c * light).clamp(0.0, 1.0))
}

/// A [0, 1] value as an 8-bit unorm channel, rounded to nearest as Vulkan's conversion does.
pub fn unorm8(value: f32) -> u8 {
    (value.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_face_towards_the_light_gets_ambient_plus_diffuse() {
        let l = light_dir_world();
        let lit = shade([1.0, 0.5, 0.0], l, l);
        assert!((lit[0] - 1.0).abs() < 1e-6 && (lit[1] - 0.5).abs() < 1e-6);
        let away = shade([1.0, 1.0, 1.0], l.map(|c| -c), l);
        assert!((away[0] - AMBIENT).abs() < 1e-6);
    }

    #[test]
    fn unorm8_rounds_to_nearest() {
        assert_eq!(unorm8(0.78), 199);
        assert_eq!(unorm8(0.82), 209);
        assert_eq!(unorm8(1.5), 255);
        assert_eq!(unorm8(-1.0), 0);
    }
}
