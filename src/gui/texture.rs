//! Turning images into egui textures that are updated in place.

use egui::{ColorImage, TextureHandle, TextureOptions};

/// A texture slot: created on first use, replaced in place afterwards.
#[derive(Default)]
pub struct TextureSlot {
    handle: Option<TextureHandle>,
}

impl TextureSlot {
    pub fn set_rgb(
        &mut self,
        ctx: &egui::Context,
        name: &str,
        image: &image::RgbImage,
        nearest: bool,
    ) {
        let (w, h) = image.dimensions();
        let color = ColorImage::from_rgb([w as usize, h as usize], image.as_raw());
        self.set(ctx, name, color, nearest);
    }

    pub fn set_rgba(&mut self, ctx: &egui::Context, name: &str, image: &image::RgbaImage) {
        let (w, h) = image.dimensions();
        let color = ColorImage::from_rgba_unmultiplied([w as usize, h as usize], image.as_raw());
        self.set(ctx, name, color, false);
    }

    fn set(&mut self, ctx: &egui::Context, name: &str, image: ColorImage, nearest: bool) {
        let options = if nearest {
            TextureOptions::NEAREST
        } else {
            TextureOptions::LINEAR
        };
        match &mut self.handle {
            Some(h) => h.set(image, options),
            None => self.handle = Some(ctx.load_texture(name, image, options)),
        }
    }

    pub fn get(&self) -> Option<&TextureHandle> {
        self.handle.as_ref()
    }
}
