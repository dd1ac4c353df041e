//! What an affordance network sees: the camera's RGB (the homework's input), or RGB plus the height
//! above the tote floor as a fourth channel.

use image::{GrayImage, RgbImage, RgbaImage};

/// The input channels of a network, recorded in its checkpoint's sidecar (`"input"`; absent means
/// RGB, as in every homework and PyTorch checkpoint).
#[derive(
    Debug,
    Clone,
    Copy,
    Default,
    PartialEq,
    Eq,
    Hash,
    serde::Serialize,
    serde::Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "snake_case")]
#[value(rename_all = "snake_case")]
pub enum ModelInput {
    /// Red, green, blue in [0, 1].
    #[default]
    Rgb,
    /// Red, green, blue, and the height above the tote floor (1 mm a level, 0 to 255 mm) in [0, 1].
    RgbHeight,
}

impl ModelInput {
    pub fn channels(self) -> usize {
        match self {
            Self::Rgb => 3,
            Self::RgbHeight => 4,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::Rgb => "rgb",
            Self::RgbHeight => "rgb_height",
        }
    }
}

impl std::fmt::Display for ModelInput {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One camera frame as a network input: its RGB and, where known, its height image (8-bit grey, 1
/// mm a level above the tote floor: `Observation::height_image`, or a label's `_height.png`).
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    pub rgb: &'a RgbImage,
    pub height_mm: Option<&'a GrayImage>,
}

impl<'a> Frame<'a> {
    /// A frame without height (enough for an RGB network).
    pub fn rgb(rgb: &'a RgbImage) -> Self {
        Self {
            rgb,
            height_mm: None,
        }
    }

    pub fn with_height(rgb: &'a RgbImage, height_mm: &'a GrayImage) -> Self {
        Self {
            rgb,
            height_mm: Some(height_mm),
        }
    }

    /// RGB with the height in the fourth channel, for an [`ModelInput::RgbHeight`] network; an
    /// error says what is missing.
    pub fn rgb_height(&self) -> Result<RgbaImage, String> {
        let height = self.height_mm.ok_or(
            "this network sees RGB and height above the tote floor, and the frame has no height image",
        )?;
        rgb_height_image(self.rgb, height)
    }
}

/// RGB and a same-size height image as one 4-channel image (height in the alpha channel).
pub fn rgb_height_image(rgb: &RgbImage, height_mm: &GrayImage) -> Result<RgbaImage, String> {
    if rgb.dimensions() != height_mm.dimensions() {
        return Err(format!(
            "the height image is {:?} pixels and the RGB image {:?}",
            height_mm.dimensions(),
            rgb.dimensions()
        ));
    }
    let pixels = (rgb.pixels().zip(height_mm.pixels()))
        .flat_map(|(c, h)| [c[0], c[1], c[2], h[0]])
        .collect();
    Ok(RgbaImage::from_raw(rgb.width(), rgb.height(), pixels).expect("sizes agree"))
}

/// The RGB part of a 4-channel input image (to show it).
pub fn rgb_part(image: &RgbaImage) -> RgbImage {
    let pixels = image.pixels().flat_map(|p| [p[0], p[1], p[2]]).collect();
    RgbImage::from_raw(image.width(), image.height(), pixels).expect("sizes agree")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_count_channels() {
        for input in [ModelInput::Rgb, ModelInput::RgbHeight] {
            assert_eq!(
                <ModelInput as clap::ValueEnum>::from_str(input.name(), false).unwrap(),
                input
            );
        }
        assert_eq!(ModelInput::Rgb.channels(), 3);
        assert_eq!(ModelInput::RgbHeight.channels(), 4);
        assert!(<ModelInput as clap::ValueEnum>::from_str("depth", false).is_err());
        let json: ModelInput = serde_json::from_str("\"rgb_height\"").unwrap();
        assert_eq!(json, ModelInput::RgbHeight);
    }

    #[test]
    fn height_goes_into_the_fourth_channel() {
        let rgb = RgbImage::from_pixel(2, 1, image::Rgb([1, 2, 3]));
        let height = GrayImage::from_raw(2, 1, vec![40, 200]).unwrap();
        let both = rgb_height_image(&rgb, &height).unwrap();
        assert_eq!(both.get_pixel(1, 0).0, [1, 2, 3, 200]);
        assert_eq!(rgb_part(&both), rgb);
        assert!(Frame::rgb(&rgb).rgb_height().is_err());
        let small = GrayImage::new(1, 1);
        assert!(rgb_height_image(&rgb, &small).is_err());
    }
}
