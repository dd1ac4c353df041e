//! With only the empty tote, the rendered depth agrees with the camera facts
//! (docs/ARCHITECTURE.md).

use crate::common;

use pickmap::geometry::camera::{Camera, HOMEWORK_CAMERA_HEIGHT_M};
use pickmap::scene::workcell::TOTE_FLOOR_TOP_M;

#[test]
fn floor_depth_under_centre_and_tote_extent_in_the_image() {
    let workcell = common::workcell();
    let mut renderer = common::renderer();
    let obs = renderer
        .observe(
            &workcell.environment_snapshot(),
            &Camera::homework_top_down(),
        )
        .unwrap();
    assert_eq!((obs.width, obs.height), (128, 128));

    let expected = HOMEWORK_CAMERA_HEIGHT_M - TOTE_FLOOR_TOP_M;
    let centre = obs.depth_at(64, 64).unwrap() as f64;
    assert!(
        (centre - expected).abs() < 0.002,
        "depth at (64, 64) = {centre}, expected {expected}"
    );
    // The camera facts: the floor under the image centre reads about 0.695.
    assert!((centre - 0.695).abs() < 0.002, "{centre}");
    assert_eq!(
        obs.mask_at(64, 64).unwrap(),
        0,
        "the tote is background in the mask"
    );

    // The camera facts: the floor spans about rows 28-100 (centre column) and columns 18-110 (centre row).
    let is_floor = |x: i64, y: i64| (obs.depth_at(x, y).unwrap() as f64 - expected).abs() < 0.003;
    let rows: Vec<i64> = (0..128).filter(|&y| is_floor(64, y)).collect();
    let cols: Vec<i64> = (0..128).filter(|&x| is_floor(x, 64)).collect();
    let (r0, r1) = (rows[0], *rows.last().unwrap());
    let (c0, c1) = (cols[0], *cols.last().unwrap());
    assert!(
        (r0 - 28).abs() <= 2 && (r1 - 100).abs() <= 2,
        "floor rows {r0}..{r1}"
    );
    assert!(
        (c0 - 18).abs() <= 2 && (c1 - 110).abs() <= 2,
        "floor columns {c0}..{c1}"
    );
    // The rim (nearer the camera) spans about rows 14-114 and runs off the left and right edges.
    let rim_depth = HOMEWORK_CAMERA_HEIGHT_M - 0.2;
    let rim_rows: Vec<i64> = (0..128)
        .filter(|&y| (obs.depth_at(64, y).unwrap() as f64 - rim_depth).abs() < 0.004)
        .collect();
    assert!(!rim_rows.is_empty());
    assert!(
        (rim_rows[0] - 14).abs() <= 2 && (rim_rows.last().unwrap() - 114).abs() <= 2,
        "rim rows {rim_rows:?}"
    );
    let edge = obs.depth_at(0, 64).unwrap() as f64;
    assert!(
        edge < expected - 0.05,
        "left edge sees a wall, not the floor: {edge}"
    );
}
