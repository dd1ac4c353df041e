//! A loss-curve image: train (blue) and test (orange) loss per epoch on a log scale, with grey
//! lines at each power of ten and a dashed mark where the learning rate dropped.

use image::{Rgb, RgbImage};
use imageproc::drawing::draw_line_segment_mut;

/// One epoch of a training history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistoryPoint {
    pub epoch: usize,
    pub train_loss: f64,
    pub test_loss: f64,
    pub learning_rate: f64,
}

pub const TRAIN_COLOR: [u8; 3] = [31, 119, 180];
pub const TEST_COLOR: [u8; 3] = [255, 127, 14];

/// Draws the curves into a `width x height` white image (log10 loss on y, epoch on x).
pub fn loss_curve(history: &[HistoryPoint], width: u32, height: u32) -> RgbImage {
    let mut img = RgbImage::from_pixel(width, height, Rgb([255, 255, 255]));
    let finite: Vec<f64> = history
        .iter()
        .flat_map(|p| [p.train_loss, p.test_loss])
        .filter(|v| v.is_finite() && *v > 0.0)
        .map(f64::log10)
        .collect();
    if history.is_empty() || finite.is_empty() {
        return img;
    }
    let lo = finite.iter().cloned().fold(f64::INFINITY, f64::min).floor();
    let hi = finite
        .iter()
        .cloned()
        .fold(f64::NEG_INFINITY, f64::max)
        .ceil()
        .max(lo + 1.0);
    let margin = 8.0;
    let (w, h) = (width as f64 - 2.0 * margin, height as f64 - 2.0 * margin);
    let last_epoch = history.last().map(|p| p.epoch).unwrap_or(0).max(1) as f64;
    let x_of = |epoch: usize| (margin + w * epoch as f64 / last_epoch) as f32;
    let y_of = |loss: f64| (margin + h * (hi - loss.log10()) / (hi - lo)) as f32;
    let grey = Rgb([210, 210, 210]);
    let mut decade = lo;
    while decade <= hi {
        let y = (margin + h * (hi - decade) / (hi - lo)) as f32;
        draw_line_segment_mut(&mut img, (margin as f32, y), ((margin + w) as f32, y), grey);
        decade += 1.0;
    }
    for pair in history.windows(2) {
        if pair[1].learning_rate < pair[0].learning_rate {
            let x = x_of(pair[1].epoch);
            let mut y = margin;
            while y < margin + h {
                draw_line_segment_mut(&mut img, (x, y as f32), (x, (y + 3.0) as f32), grey);
                y += 6.0;
            }
        }
    }
    for (color, pick) in [
        (
            TRAIN_COLOR,
            (|p: &HistoryPoint| p.train_loss) as fn(&HistoryPoint) -> f64,
        ),
        (TEST_COLOR, |p: &HistoryPoint| p.test_loss),
    ] {
        for pair in history.windows(2) {
            let (a, b) = (pick(&pair[0]), pick(&pair[1]));
            if a > 0.0 && b > 0.0 && a.is_finite() && b.is_finite() {
                draw_line_segment_mut(
                    &mut img,
                    (x_of(pair[0].epoch), y_of(a)),
                    (x_of(pair[1].epoch), y_of(b)),
                    Rgb(color),
                );
            }
        }
    }
    img
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_falling_loss_runs_from_top_left_to_bottom_right() {
        let history: Vec<HistoryPoint> = (0..=10)
            .map(|e| HistoryPoint {
                epoch: e,
                train_loss: 10f64.powf(-(e as f64) / 10.0),
                test_loss: 1.0,
                learning_rate: 1e-3,
            })
            .collect();
        let img = loss_curve(&history, 120, 80);
        // Loss 1 at epoch 0 is the top line (log10 range [-1, 0]); 0.1 at the last epoch the bottom.
        assert_eq!(img.get_pixel(8, 8).0, TEST_COLOR);
        let bottom_right = img.get_pixel(111, 71).0;
        assert_eq!(bottom_right, TRAIN_COLOR);
    }
}
