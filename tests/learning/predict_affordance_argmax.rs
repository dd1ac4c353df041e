//! predict's argmax over 8 rotated heat maps: the winning pixel maps back by +a_k into the original
//! image, and failure suppression (a Gaussian of sigma 4 px around a past attempt, in its bin) moves
//! the choice to the next best peak.

use pickmap::geometry::grasp::ImageGrasp;
use pickmap::learning::model::predict::{pick_from_heatmaps, rotated_pixel_to_grasp};
use pickmap::vision::warp::rotate_point;

const S: u32 = 128;

fn maps_with_peaks(peaks: &[(usize, (u32, u32), f32)]) -> Vec<Vec<f32>> {
    let mut maps = vec![vec![0.01f32; (S * S) as usize]; 8];
    for &(k, (x, y), v) in peaks {
        maps[k][(y * S + x) as usize] = v;
    }
    maps
}

#[test]
fn the_best_peak_wins_and_maps_back_into_the_original_image() {
    // A grasp at (80, 50) with angle 67.5 (bin 3) appears in rotated image 3 at its -67.5 rotation.
    let original = (80.0, 50.0);
    let r = rotate_point(original, -67.5, S, S);
    let pixel = (r.0.round() as u32, r.1.round() as u32);
    let maps = maps_with_peaks(&[(3, pixel, 0.9), (6, (20, 20), 0.5)]);
    let (bin, at, value) = pick_from_heatmaps(&maps, &[], S, S);
    assert_eq!((bin, at, value), (3, pixel, 0.9));
    let g = rotated_pixel_to_grasp(at, bin, S, S);
    assert_eq!(g.angle_deg, 67.5);
    assert!(
        (g.x - original.0).abs() <= 0.75 && (g.y - original.1).abs() <= 0.75,
        "{g:?}"
    );
}

#[test]
fn a_suppressed_past_attempt_gives_way_to_the_next_peak() {
    let original = (80.0, 50.0);
    let r = rotate_point(original, -67.5, S, S);
    let pixel = (r.0.round() as u32, r.1.round() as u32);
    let maps = maps_with_peaks(&[(3, pixel, 0.9), (6, (20, 20), 0.5)]);
    // The past attempt was that grasp (angle 250 = 70 mod 180, nearest bin 3).
    let past = [ImageGrasp::new(original.0, original.1, 250.0)];
    let (bin, at, value) = pick_from_heatmaps(&maps, &past, S, S);
    assert_eq!((bin, at), (6, (20, 20)));
    assert_eq!(value, 0.5);
    // The same attempt in another bin does not suppress bin 3.
    let other_bin = [ImageGrasp::new(original.0, original.1, 0.0)];
    assert_eq!(pick_from_heatmaps(&maps, &other_bin, S, S).0, 3);
}

#[test]
fn nan_never_wins() {
    let mut maps = maps_with_peaks(&[(1, (60, 60), 0.3)]);
    maps[0][(64 * S + 64) as usize] = f32::NAN;
    assert_eq!(pick_from_heatmaps(&maps, &[], S, S).0, 1);
}

#[test]
fn a_peak_in_a_rotated_corner_is_never_chosen() {
    // Pixel (2, 2) of rotation 4 (90 degrees) maps back inside; (1, 1) of rotation 2 (45 degrees)
    // maps back outside the image (the corner of a rotated image is padding).
    let outside = rotate_point((1.0, 1.0), 45.0, S, S);
    assert!(outside.0 < 0.0 || outside.1 < 0.0 || outside.0 >= 127.5 || outside.1 >= 127.5);
    let maps = maps_with_peaks(&[(2, (1, 1), 0.99), (5, (70, 60), 0.4)]);
    let (bin, at, _) = pick_from_heatmaps(&maps, &[], S, S);
    assert_eq!((bin, at), (5, (70, 60)));
}
