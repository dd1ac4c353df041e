//! Grasp prediction. Affordance: the 8 rotated observations (image rotated by `-a_k`) as one batch,
//! sigmoid, optional failure suppression, argmax over (bin, y, x), the winning pixel rotated back by
//! `+a_k`. Action regression: one forward pass and `recover_action`. Both come with the homework's
//! visualisation.

use candle_core::Device;
use image::{Rgb, RgbImage};

use super::Net;
use super::action_regression::ActionRegression;
use super::input::{Frame, ModelInput, rgb_part};
use super::mini_unet::{MiniUNet, images_to_tensor};
use crate::dataset::transforms::recover_action;
use crate::geometry::grasp::{ImageGrasp, ROTATION_BINS, bin_angle_deg, nearest_bin};
use crate::vision::colormap::viridis_image;
use crate::vision::draw::draw_grasp;
use crate::vision::gaussian::gaussian_map;
use crate::vision::warp::{Image8, WarpPixel, rotate_image, rotate_point};

/// Spread of the Gaussian subtracted around a past attempt (px).
pub const SUPPRESSION_SIGMA_PX: f64 = 4.0;
/// Colour of a predicted grasp in the visualisations.
pub const PREDICTION_COLOR: [u8; 3] = [0, 255, 0];

/// What the affordance model predicts for one observation.
#[derive(Debug, Clone)]
pub struct AffordancePrediction {
    /// The grasp in the original image: `(x, y)` rotated back, angle `a_k` of the winning bin.
    pub grasp: ImageGrasp,
    pub bin: usize,
    /// The winning pixel in rotated image `bin`.
    pub pixel_in_rotated: (u32, u32),
    /// The (suppressed) affordance at the winning pixel.
    pub affordance: f32,
    /// The 8 heat maps after the sigmoid (before suppression), row-major, `width * height` each;
    /// map `k` is in the frame of rotated image `k`.
    pub heatmaps: Vec<Vec<f32>>,
    /// The 8 rotated observations.
    pub rotated: Vec<RgbImage>,
    pub width: u32,
    pub height: u32,
}

/// Runs the affordance model on `frame` (its height image is needed when the model sees height);
/// `past_attempts` (most recent last) are suppressed in their bins before the argmax.
pub fn predict_affordance(
    model: &MiniUNet,
    frame: Frame,
    past_attempts: &[ImageGrasp],
) -> candle_core::Result<AffordancePrediction> {
    let (w, h) = frame.rgb.dimensions();
    let (x, rotated) = match model.input() {
        ModelInput::Rgb => {
            let rotated = rotations(frame.rgb);
            (tensor_of(&rotated)?, rotated)
        }
        ModelInput::RgbHeight => {
            let both = frame.rgb_height().map_err(candle_core::Error::Msg)?;
            let rotated = rotations(&both);
            let x = tensor_of(&rotated)?;
            (x, rotated.iter().map(rgb_part).collect())
        }
    };
    let probabilities = candle_nn::ops::sigmoid(&model.forward_fast(&x)?)?;
    let heatmaps: Vec<Vec<f32>> = (0..ROTATION_BINS)
        .map(|k| probabilities.get(k)?.flatten_all()?.to_vec1::<f32>())
        .collect::<candle_core::Result<_>>()?;
    Ok(AffordancePrediction::from_heatmaps(
        heatmaps,
        rotated,
        (w, h),
        past_attempts,
    ))
}

/// The image rotated by minus each bin's angle.
fn rotations<P: WarpPixel>(image: &Image8<P>) -> Vec<Image8<P>> {
    (0..ROTATION_BINS)
        .map(|k| rotate_image(image, -bin_angle_deg(k)))
        .collect()
}

fn tensor_of<P: WarpPixel>(images: &[Image8<P>]) -> candle_core::Result<candle_core::Tensor> {
    let refs: Vec<&Image8<P>> = images.iter().collect();
    images_to_tensor(&refs, &Device::Cpu)
}

impl AffordancePrediction {
    /// A prediction from the 8 heat maps and rotated images of a `size` observation, its grasp the
    /// argmax with `suppressed` grasps suppressed.
    pub fn from_heatmaps(
        heatmaps: Vec<Vec<f32>>,
        rotated: Vec<RgbImage>,
        size: (u32, u32),
        suppressed: &[ImageGrasp],
    ) -> Self {
        let mut prediction = Self {
            grasp: ImageGrasp::new(0.0, 0.0, 0.0),
            bin: 0,
            pixel_in_rotated: (0, 0),
            affordance: 0.0,
            heatmaps,
            rotated,
            width: size.0,
            height: size.1,
        };
        prediction.pick(suppressed);
        prediction
    }

    /// Scales every heat map down around each of `failed` (in every rotation, at its position in
    /// that rotation's frame): by `1 - fraction * g`, `g` a Gaussian of `sigma_px` with peak 1. The
    /// maps stay probabilities (never negative, unlike [`pick_from_heatmaps`]'s subtraction), so a
    /// discounted object comes after the objects not yet failed on but, until failed on again and
    /// again, before the empty floor. Call [`Self::pick`] afterwards.
    pub fn discount_around(&mut self, failed: &[ImageGrasp], fraction: f32, sigma_px: f64) {
        let (w, h) = (self.width, self.height);
        for g in failed {
            for (k, map) in self.heatmaps.iter_mut().enumerate() {
                let centre = rotate_point((g.x, g.y), -bin_angle_deg(k), w, h);
                for (v, d) in map.iter_mut().zip(gaussian_map(w, h, centre, sigma_px)) {
                    *v *= 1.0 - fraction * d;
                }
            }
        }
    }

    /// Scales every heat map by `factor`, an image-frame map (row-major, the input's size): each
    /// rotation's pixel takes the factor of the image pixel it came from. Call [`Self::pick`]
    /// afterwards.
    pub fn scale_by_image(&mut self, factor: &[f32]) {
        let (w, h) = (self.width, self.height);
        for (k, map) in self.heatmaps.iter_mut().enumerate() {
            for (i, v) in map.iter_mut().enumerate() {
                let q = ((i as u32 % w) as f64, (i as u32 / w) as f64);
                let (x, y) = rotate_point(q, bin_angle_deg(k), w, h);
                let (x, y) = (x.round(), y.round());
                if x >= 0.0 && y >= 0.0 && x < w as f64 && y < h as f64 {
                    *v *= factor[y as usize * w as usize + x as usize];
                }
            }
        }
    }

    /// Sets the grasp to the argmax of the heat maps with `suppressed` grasps suppressed (see
    /// [`pick_from_heatmaps`]).
    pub fn pick(&mut self, suppressed: &[ImageGrasp]) {
        let (bin, pixel, affordance) =
            pick_from_heatmaps(&self.heatmaps, suppressed, self.width, self.height);
        self.grasp = rotated_pixel_to_grasp(pixel, bin, self.width, self.height);
        self.bin = bin;
        self.pixel_in_rotated = pixel;
        self.affordance = affordance;
    }

    /// Moves the grasp to the best one `executable` accepts: each rejected grasp is suppressed like a
    /// past attempt (on top of `past`) and the argmax taken again, at most `max_rejected` times (the
    /// last choice stands then). Returns the rejected grasps, in order.
    pub fn pick_executable(
        &mut self,
        past: &[ImageGrasp],
        max_rejected: usize,
        mut executable: impl FnMut(&ImageGrasp) -> bool,
    ) -> Vec<ImageGrasp> {
        let mut rejected = Vec::new();
        while rejected.len() < max_rejected && !executable(&self.grasp) {
            rejected.push(self.grasp);
            let suppressed: Vec<ImageGrasp> = past.iter().chain(&rejected).copied().collect();
            self.pick(&suppressed);
        }
        rejected
    }

    /// The homework's layout: the 8 (rotated image | heat map) pairs in a 4 x 2 grid, rows split by a
    /// grey line, the grasp drawn (horizontal) on the winning rotated image.
    pub fn visualisation(&self) -> RgbImage {
        let (w, h) = (self.width, self.height);
        let separator = 2;
        let rows = ROTATION_BINS as u32 / 2;
        let mut canvas = RgbImage::from_pixel(
            4 * w,
            rows * h + (rows - 1) * separator,
            Rgb([127, 127, 127]),
        );
        for k in 0..ROTATION_BINS {
            let (row, col) = (k as u32 / 2, k as u32 % 2);
            let mut left = self.rotated[k].clone();
            if k == self.bin {
                let (px, py) = self.pixel_in_rotated;
                draw_grasp(
                    &mut left,
                    &ImageGrasp::new(px as f64, py as f64, 0.0),
                    PREDICTION_COLOR,
                );
            }
            let right = viridis_image(&self.heatmaps[k], w, h, 0.0, 1.0);
            let (x0, y0) = (col * 2 * w, row * (h + separator));
            image::imageops::replace(&mut canvas, &left, x0 as i64, y0 as i64);
            image::imageops::replace(&mut canvas, &right, (x0 + w) as i64, y0 as i64);
        }
        canvas
    }
}

/// The action-regression model's grasp for `image`.
pub fn predict_action(
    model: &ActionRegression,
    image: &RgbImage,
) -> candle_core::Result<ImageGrasp> {
    let x = images_to_tensor(&[image], &Device::Cpu)?;
    let out = model.forward(&x, true)?.get(0)?.to_vec1::<f32>()?;
    Ok(recover_action([out[0], out[1], out[2]]))
}

/// The image with a grasp drawn in the prediction colour (and an optional target in white).
pub fn action_visualisation(
    image: &RgbImage,
    prediction: &ImageGrasp,
    target: Option<&ImageGrasp>,
) -> RgbImage {
    let mut img = image.clone();
    if let Some(t) = target {
        draw_grasp(&mut img, t, [255, 255, 255]);
    }
    draw_grasp(&mut img, prediction, PREDICTION_COLOR);
    img
}

/// One prediction of either model: the grasp, its score (affordance only) and the visualisation.
pub struct Prediction {
    pub grasp: ImageGrasp,
    pub affordance: Option<f32>,
    pub visualisation: RgbImage,
    pub heatmaps: Option<AffordancePrediction>,
}

/// Predicts with whichever network `net` is.
pub fn predict(
    net: &Net,
    frame: Frame,
    past_attempts: &[ImageGrasp],
) -> candle_core::Result<Prediction> {
    let image = frame.rgb;
    Ok(match net {
        Net::Affordance(m) => {
            let p = predict_affordance(m, frame, past_attempts)?;
            Prediction {
                grasp: p.grasp,
                affordance: Some(p.affordance),
                visualisation: p.visualisation(),
                heatmaps: Some(p),
            }
        }
        Net::ActionRegression(m) => {
            let grasp = predict_action(m, image)?;
            Prediction {
                grasp,
                affordance: None,
                visualisation: action_visualisation(image, &grasp, None),
                heatmaps: None,
            }
        }
    })
}

/// The argmax over (bin, y, x) of the 8 heat maps after subtracting a Gaussian (sigma 4 px, peak 1)
/// around each past attempt in its own bin (at its position in that bin's rotated frame). Returns the
/// bin, the pixel in that rotated frame and the suppressed value; NaN never wins, and pixels that
/// rotate back outside the original image are never chosen.
pub fn pick_from_heatmaps(
    heatmaps: &[Vec<f32>],
    past_attempts: &[ImageGrasp],
    width: u32,
    height: u32,
) -> (usize, (u32, u32), f32) {
    let mut scored = heatmaps.to_vec();
    for past in past_attempts {
        let k = nearest_bin(past.angle_deg);
        let centre = rotate_point((past.x, past.y), -bin_angle_deg(k), width, height);
        if let Some(map) = scored.get_mut(k) {
            for (v, g) in
                map.iter_mut()
                    .zip(gaussian_map(width, height, centre, SUPPRESSION_SIGMA_PX))
            {
                *v -= g;
            }
        }
    }
    let (mut best, mut best_value) = ((0, 0), f32::NEG_INFINITY);
    let (wf, hf) = (width as f64 - 0.5, height as f64 - 0.5);
    for (k, map) in scored.iter().enumerate() {
        for (i, &v) in map.iter().enumerate() {
            if v > best_value {
                // Only pixels that rotate back into the original image (the rotated image's
                // corners are padding): a grasp there could not be executed.
                let (x, y) = ((i as u32 % width) as f64, (i as u32 / width) as f64);
                let (ox, oy) = rotate_point((x, y), bin_angle_deg(k), width, height);
                if ox >= -0.5 && oy >= -0.5 && ox < wf && oy < hf {
                    (best, best_value) = ((k, i), v);
                }
            }
        }
    }
    let (bin, index) = best;
    (
        bin,
        ((index as u32) % width, (index as u32) / width),
        best_value,
    )
}

/// Where a pixel of rotated image `bin` is in the original image, as a grasp of angle `a_bin`.
pub fn rotated_pixel_to_grasp(
    pixel: (u32, u32),
    bin: usize,
    width: u32,
    height: u32,
) -> ImageGrasp {
    let p = rotate_point(
        (pixel.0 as f64, pixel.1 as f64),
        bin_angle_deg(bin),
        width,
        height,
    );
    ImageGrasp::new(p.0, p.1, bin_angle_deg(bin))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_peak_prediction() -> AffordancePrediction {
        // Bin 0 peaks at (20, 30) (0.9), bin 0 has a second peak at (100, 90) (0.5).
        let (w, h) = (128u32, 128u32);
        let mut map = vec![0.0f32; (w * h) as usize];
        map[(30 * w + 20) as usize] = 0.9;
        map[(90 * w + 100) as usize] = 0.5;
        let mut heatmaps = vec![vec![0.0f32; (w * h) as usize]; ROTATION_BINS];
        heatmaps[0] = map;
        AffordancePrediction::from_heatmaps(
            heatmaps,
            vec![RgbImage::new(w, h); ROTATION_BINS],
            (w, h),
            &[],
        )
    }

    #[test]
    fn a_failure_discounts_its_pixel_in_every_rotation() {
        let mut p = two_peak_prediction();
        // A failure at the peak's pixel, but at 45 degrees: the homework suppression works in that
        // rotation's map only, so bin 0's peak still wins.
        let failed = ImageGrasp::new(20.0, 30.0, 45.0);
        p.pick(&[failed]);
        assert_eq!((p.grasp.x, p.grasp.y), (20.0, 30.0));
        p.discount_around(&[failed], 0.8, 4.0);
        let at =
            |p: &AffordancePrediction, x: u32, y: u32| p.heatmaps[0][(y * p.width + x) as usize];
        // 0.9 * (1 - 0.8) at the failed pixel; the other peak, 100 px away, untouched.
        assert!((at(&p, 20, 30) - 0.18).abs() < 1e-5, "{}", at(&p, 20, 30));
        assert_eq!(at(&p, 100, 90), 0.5);
        p.pick(&[]);
        assert_eq!((p.grasp.x, p.grasp.y, p.affordance), (100.0, 90.0, 0.5));
        // A probability stays a probability: the discounted map is nowhere negative.
        assert!(p.heatmaps.iter().flatten().all(|&v| v >= 0.0));
    }

    #[test]
    fn an_image_factor_scales_each_rotation_where_its_pixel_came_from() {
        let mut p = two_peak_prediction();
        // Rotation 2 (45 degrees) rates image pixel (96, 64) highest, at its place in that frame.
        let (w, h) = (p.width, p.height);
        let r = rotate_point((96.0, 64.0), -45.0, w, h);
        p.heatmaps[2][(r.1.round() as u32 * w + r.0.round() as u32) as usize] = 0.95;
        p.pick(&[]);
        assert_eq!(p.bin, 2);
        assert!((p.grasp.x - 96.0).abs() < 1.0 && (p.grasp.y - 64.0).abs() < 1.0);
        // An image-frame factor of 0.1 over a 5 x 5 block around (96, 64): rotation 2's peak sinks
        // to 0.095, so bin 0's (20, 30) wins again; 1 elsewhere leaves every other value alone.
        let mut factor = vec![1.0f32; (w * h) as usize];
        for y in 62..=66 {
            for x in 94..=98 {
                factor[(y * w + x) as usize] = 0.1;
            }
        }
        p.scale_by_image(&factor);
        p.pick(&[]);
        assert_eq!((p.bin, p.grasp.x, p.grasp.y), (0, 20.0, 30.0));
        let top2 = p.heatmaps[2].iter().cloned().fold(0.0f32, f32::max);
        assert!((top2 - 0.095).abs() < 1e-6, "{top2}");
        assert_eq!(p.heatmaps[0][(90 * w + 100) as usize], 0.5);
    }

    #[test]
    fn an_unexecutable_argmax_gives_way_to_the_next_peak() {
        let mut p = two_peak_prediction();
        assert_eq!((p.grasp.x, p.grasp.y), (20.0, 30.0));
        // Everything left of x = 64 cannot be executed (say, out of the arm's reach).
        let rejected = p.pick_executable(&[], 16, |g| g.x > 64.0);
        assert_eq!(rejected.len(), 1, "{rejected:?}");
        assert_eq!((rejected[0].x, rejected[0].y), (20.0, 30.0));
        assert_eq!((p.grasp.x, p.grasp.y, p.affordance), (100.0, 90.0, 0.5));
    }

    #[test]
    fn an_executable_argmax_is_kept_and_the_rejections_are_bounded() {
        let mut p = two_peak_prediction();
        assert!(p.pick_executable(&[], 16, |_| true).is_empty());
        assert_eq!((p.grasp.x, p.grasp.y), (20.0, 30.0));
        // Nothing is executable: it gives up after the bound, with the last choice standing.
        let rejected = p.pick_executable(&[], 3, |_| false);
        assert_eq!(rejected.len(), 3);
        assert!(p.grasp.x.is_finite() && p.grasp.y.is_finite());
    }

    #[test]
    fn a_pixel_in_rotation_2_maps_back_by_plus_45_degrees() {
        // Rotating the image by -45 moves (96, 64) to where? Back-rotating must return it.
        let original = (96.0, 64.0);
        let rotated = rotate_point(original, -45.0, 128, 128);
        let g = rotated_pixel_to_grasp(
            (rotated.0.round() as u32, rotated.1.round() as u32),
            2,
            128,
            128,
        );
        assert!(
            (g.x - original.0).abs() < 1.0 && (g.y - original.1).abs() < 1.0,
            "{g:?}"
        );
        assert_eq!(g.angle_deg, 45.0);
    }
}
