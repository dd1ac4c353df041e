//! The renderer the rest of the program holds: wgpu or the CPU rasteriser behind one interface.

use super::cpu_renderer::CpuRenderer;
use super::device::RenderDevice;
use super::gpu::{Gpu, RenderError};
use super::gpu_renderer::GpuRenderer;
use crate::geometry::camera::Camera;
use crate::geometry::observation::Observation;
use crate::scene::snapshot::SceneSnapshot;

/// Colour (RGBA8), depth along the optical axis (m; `far` where nothing was drawn) and mask ids, row-major.
#[derive(Debug, Clone)]
pub struct RenderOutput {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<u8>,
    pub depth_m: Vec<f32>,
    pub mask: Vec<u32>,
}

/// The image size of `camera`, or an error when a side is 0 or above `max_side_px`.
pub(crate) fn image_size(camera: &Camera, max_side_px: u32) -> Result<(u32, u32), RenderError> {
    let k = camera.intrinsics;
    let fits = |side: u32| (1..=max_side_px).contains(&side);
    if fits(k.width_px) && fits(k.height_px) {
        Ok((k.width_px, k.height_px))
    } else {
        Err(RenderError::BadSize {
            width: k.width_px,
            height: k.height_px,
            max: max_side_px,
        })
    }
}

enum Backend {
    Gpu(Box<GpuRenderer>),
    Cpu(CpuRenderer),
}

/// Draws snapshots through any camera; it never creates a window.
pub struct Renderer {
    backend: Backend,
    device: RenderDevice,
}

impl Renderer {
    /// A renderer on `device` (a [`Gpu`] converts into one).
    pub fn new(device: impl Into<RenderDevice>) -> Self {
        let device = device.into();
        let backend = match &device {
            RenderDevice::Gpu(gpu) => Backend::Gpu(Box::new(GpuRenderer::new(gpu.clone()))),
            RenderDevice::Cpu => Backend::Cpu(CpuRenderer::new()),
        };
        Self { backend, device }
    }

    /// The CPU rasteriser.
    pub fn cpu() -> Self {
        Self::new(RenderDevice::Cpu)
    }

    pub fn device(&self) -> &RenderDevice {
        &self.device
    }

    /// The wgpu device, when this renderer draws on one.
    pub fn gpu(&self) -> Option<&Gpu> {
        self.device.gpu()
    }

    /// Renders `snapshot` through `camera`: colour, depth and mask.
    pub fn render(
        &mut self,
        snapshot: &SceneSnapshot,
        camera: &Camera,
    ) -> Result<RenderOutput, RenderError> {
        match &mut self.backend {
            Backend::Gpu(r) => r.render(snapshot, camera),
            Backend::Cpu(r) => r.render(snapshot, camera),
        }
    }

    /// The camera observation: RGB, depth (m) and instance mask.
    pub fn observe(
        &mut self,
        snapshot: &SceneSnapshot,
        camera: &Camera,
    ) -> Result<Observation, RenderError> {
        let out = self.render(snapshot, camera)?;
        let rgb = out
            .rgba
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect();
        Ok(Observation {
            width: out.width,
            height: out.height,
            rgb,
            depth_m: out.depth_m,
            mask: out.mask,
        })
    }

    /// A colour image of any size from any camera (e.g. the GUI's orbit view), RGBA8 row-major.
    pub fn render_view(
        &mut self,
        snapshot: &SceneSnapshot,
        camera: &Camera,
    ) -> Result<image::RgbaImage, RenderError> {
        let out = self.render(snapshot, camera)?;
        Ok(image::RgbaImage::from_raw(out.width, out.height, out.rgba)
            .expect("a render has width*height*4 bytes"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::camera::Intrinsics;

    #[test]
    fn the_cpu_renderer_refuses_an_empty_or_huge_image_with_the_numbers() {
        let mut k = Intrinsics::homework();
        k.width_px = 0;
        let camera = Camera::top_down(k, nalgebra::Point3::new(0.5, 0.0, 0.7));
        let e = Renderer::cpu()
            .render(&SceneSnapshot::default(), &camera)
            .unwrap_err();
        assert!(e.to_string().contains("0x128"), "{e}");
        assert!(image_size(&camera, 8192).is_err());
        k.width_px = 9000;
        let camera = Camera::top_down(k, nalgebra::Point3::new(0.5, 0.0, 0.7));
        assert!(matches!(
            image_size(&camera, 8192),
            Err(RenderError::BadSize {
                width: 9000,
                max: 8192,
                ..
            })
        ));
    }

    #[test]
    fn an_empty_scene_is_background_far_depth_and_mask_zero() {
        let camera = Camera::homework_top_down();
        let out = Renderer::cpu()
            .render(&SceneSnapshot::default(), &camera)
            .unwrap();
        let far = camera.intrinsics.far_m as f32;
        assert!(out.depth_m.iter().all(|&d| d == far));
        assert!(out.mask.iter().all(|&m| m == 0));
        assert_eq!(&out.rgba[..4], &[199, 209, 219, 255]);
    }
}
