//! A learned pick moved onto the middle of the surface it lands on, from the depth image alone: a
//! heat map's peak on a box's edge has the pads pinch a corner, which slips in the lift.

use std::collections::VecDeque;

use nalgebra::{Point3, Vector2};

use super::oracle_planner::{GraspFrame, crown};

use crate::geometry::camera::Camera;
use crate::geometry::grasp::ImageGrasp;
use crate::geometry::observation::Observation;
use crate::scene::GripperGeometry;
use crate::scene::workcell::{TOTE_FLOOR_TOP_M, Tote};

/// Neighbouring pixels lie on one surface when their heights differ by at most this (m): a box's
/// top or a can's crown is continuous, the drop to a neighbour or the floor is not.
pub const SURFACE_STEP_M: f64 = 0.006;
/// Points this close to the tote floor (m) are the floor, never part of an object's surface.
pub const FLOOR_BAND_M: f64 = 0.004;
/// The surface the pads close round: at most this far below the pick's own surface (m).
pub const SURFACE_DEPTH_M: f64 = 0.02;
/// Points this close to tote 1's inner walls (m) are the walls' faces as the camera sees them near
/// the rim, not an object.
pub const WALL_BAND_M: f64 = 0.01;
/// Largest move across the closing line and along it (m): off a box's edge onto its middle, too
/// little to walk onto another object.
pub const MAX_SHIFT_M: f64 = 0.04;

/// `grasp` moved onto the middle of the surface under it, with the same angle: across the closing
/// line to the centroid of the surface between the open pads, then along it to the centroid of the
/// surface's highest points in the pads' strip (the oracle's crown, within
/// [`super::oracle_planner::TOP_CENTROID_BAND_M`]). The surface is the pixels connected to the
/// pick's pixel in small height steps ([`SURFACE_STEP_M`]) within the open fingers' reach plus the
/// largest move. `None` when the pick has no depth or no surface to centre on (the floor); the same
/// grasp when the move would be larger than [`MAX_SHIFT_M`] or would land off the surface.
pub fn centred_on_surface(
    obs: &Observation,
    camera: &Camera,
    grasp: &ImageGrasp,
    gripper: &GripperGeometry,
) -> Option<ImageGrasp> {
    let (x0, y0) = (grasp.x.round() as i64, grasp.y.round() as i64);
    let depth_m = obs.depth_at(x0, y0).ok()? as f64;
    let GraspFrame {
        surface,
        closing,
        normal,
        ..
    } = GraspFrame::new(
        camera,
        (grasp.x, grasp.y),
        grasp.angle_deg,
        depth_m,
        gripper,
    )?;
    if surface.z < TOTE_FLOOR_TOP_M + FLOOR_BAND_M {
        return None;
    }
    // Far enough to see the far side of a top the move may centre on.
    let reach_m = gripper.finger_outer_m + MAX_SHIFT_M;
    let points: Vec<Point3<f64>> = (connected_surface(obs, camera, (x0, y0), &surface, reach_m))
        .into_iter()
        .map(|(_, p)| p)
        .collect();
    let offset = |p: &Point3<f64>| {
        let d = Vector2::new(p.x - surface.x, p.y - surface.y);
        (d.dot(&closing), d.dot(&normal))
    };
    let mean = |v: Vec<f64>| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    let offsets: Vec<(f64, f64)> = points.iter().map(offset).collect();
    let across_m = mean(
        (offsets.iter())
            .filter(|(along, _)| along.abs() <= gripper.finger_travel_m)
            .map(|&(_, across)| across)
            .collect(),
    )?;
    // Along the closing line, the middle of the highest points in the pads' strip: a lying can's
    // side facing away from the camera is hidden, so all of its visible points lie off its middle.
    let strip = (points.iter().zip(&offsets))
        .filter(|(_, (_, across))| (across - across_m).abs() <= gripper.pad_width_m / 2.0)
        .map(|(p, &(along, _))| (p.z, along));
    let along_m = mean(crown(strip)).unwrap_or(0.0);
    let unchanged = Some(*grasp);
    if across_m.abs() > MAX_SHIFT_M || along_m.abs() > MAX_SHIFT_M {
        return unchanged;
    }
    let centre = Point3::new(
        surface.x + along_m * closing.x + across_m * normal.x,
        surface.y + along_m * closing.y + across_m * normal.y,
        surface.z,
    );
    let Ok(pixel) = camera.world_to_pixel(&centre) else {
        return unchanged;
    };
    let moved = ImageGrasp::new(pixel.x, pixel.y, grasp.angle_deg);
    // The middle must itself lie on the surface (a ring's middle is a hole).
    let on_surface = (obs
        .depth_at(pixel.x.round() as i64, pixel.y.round() as i64)
        .ok())
    .and_then(|d| camera.pixel_to_world(pixel.x, pixel.y, d as f64).ok())
    .is_some_and(|p| (p.z - surface.z).abs() <= SURFACE_DEPTH_M);
    if on_surface { Some(moved) } else { unchanged }
}

/// Whether `grasp`'s pixel shows something to hold: a point at least [`FLOOR_BAND_M`] above tote 1's
/// floor and at least [`WALL_BAND_M`] inside its walls, not the bare floor, a wall or what lies
/// outside the tote (depth only; the tote's place is a fact of the workcell, like the camera's).
pub fn lands_on_an_object(obs: &Observation, camera: &Camera, grasp: &ImageGrasp) -> bool {
    let (x, y) = (grasp.x.round() as i64, grasp.y.round() as i64);
    (obs.depth_at(x, y).ok())
        .and_then(|d| camera.pixel_to_world(grasp.x, grasp.y, d as f64).ok())
        .is_some_and(|p| {
            Tote::One.is_over_inset(&p, WALL_BAND_M) && p.z >= TOTE_FLOOR_TOP_M + FLOOR_BAND_M
        })
}

/// The pixels (`(x, y)`) of the surface under `pixel` in `obs`: connected to it in small height
/// steps ([`SURFACE_STEP_M`]), above the floor band, at most [`SURFACE_DEPTH_M`] below its point and
/// within `reach_m` of it. Empty when the pixel has no depth or shows the floor.
pub fn surface_under(
    obs: &Observation,
    camera: &Camera,
    pixel: (i64, i64),
    reach_m: f64,
) -> Vec<(i64, i64)> {
    let Some(surface) = (obs.depth_at(pixel.0, pixel.1).ok())
        .and_then(|d| (camera.pixel_to_world(pixel.0 as f64, pixel.1 as f64, d as f64)).ok())
    else {
        return Vec::new();
    };
    (connected_surface(obs, camera, pixel, &surface, reach_m).into_iter())
        .map(|(px, _)| px)
        .collect()
}

/// The pixels connected to `start` (4-neighbours) in height steps of at most [`SURFACE_STEP_M`],
/// above the floor band, at most [`SURFACE_DEPTH_M`] below `surface` and within `reach_m` of it in
/// the floor plane, each with its world point.
fn connected_surface(
    obs: &Observation,
    camera: &Camera,
    start: (i64, i64),
    surface: &Point3<f64>,
    reach_m: f64,
) -> Vec<((i64, i64), Point3<f64>)> {
    let (w, h) = (obs.width as i64, obs.height as i64);
    let point_at = |x: i64, y: i64| {
        let d = obs.depth_at(x, y).ok()? as f64;
        let p = camera.pixel_to_world(x as f64, y as f64, d).ok()?;
        let near = (p.x - surface.x).hypot(p.y - surface.y) <= reach_m;
        let in_band = p.z >= TOTE_FLOOR_TOP_M + FLOOR_BAND_M && p.z >= surface.z - SURFACE_DEPTH_M;
        (near && in_band).then_some(p)
    };
    let mut seen = vec![false; (w * h) as usize];
    let mut out = Vec::new();
    let Some(first) = point_at(start.0, start.1) else {
        return out;
    };
    seen[(start.1 * w + start.0) as usize] = true;
    let mut queue = VecDeque::from([(start, first)]);
    while let Some(((x, y), p)) = queue.pop_front() {
        out.push(((x, y), p));
        for (nx, ny) in [(x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)] {
            if nx < 0 || ny < 0 || nx >= w || ny >= h || seen[(ny * w + nx) as usize] {
                continue;
            }
            if let Some(q) = point_at(nx, ny)
                && (q.z - p.z).abs() <= SURFACE_STEP_M
            {
                seen[(ny * w + nx) as usize] = true;
                queue.push_back(((nx, ny), q));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shipped gripper's dimensions, read from its URDF.
    fn gripper() -> GripperGeometry {
        GripperGeometry::shipped()
    }

    /// A box's pixels `(x0, x1, y0, y1)` (inclusive) and its height above the tote floor (m).
    type ImageBox = ((i64, i64, i64, i64), f64);

    /// A 128 x 128 observation of the tote floor with `boxes` standing on it, as the homework camera
    /// sees them (depth along the optical axis).
    fn scene(camera: &Camera, boxes: &[ImageBox]) -> Observation {
        let eye_z = camera.world_from_camera.translation.z;
        let mut depth_m = vec![(eye_z - TOTE_FLOOR_TOP_M) as f32; 128 * 128];
        for &((x0, x1, y0, y1), height_m) in boxes {
            for y in y0..=y1 {
                for x in x0..=x1 {
                    depth_m[(y * 128 + x) as usize] = (eye_z - TOTE_FLOOR_TOP_M - height_m) as f32;
                }
            }
        }
        Observation {
            width: 128,
            height: 128,
            rgb: vec![0; 128 * 128 * 3],
            depth_m,
            mask: vec![0; 128 * 128],
        }
    }

    #[test]
    fn only_a_pixel_on_an_object_inside_the_walls_lands_on_an_object() {
        let camera = Camera::homework_top_down();
        // A box 3 cm tall in the middle, and at pixel (0, 64) a point 0.19 m above the floor: at
        // depth 0.505 m it lies 0.424 m to the side (world -y), on the inner face of the wall just
        // under the rim (the walls stand 0.425 m from the tote's middle).
        let mut obs = scene(&camera, &[((60, 68, 60, 68), 0.03)]);
        let eye_z = camera.world_from_camera.translation.z;
        obs.depth_m[64 * 128] = (eye_z - TOTE_FLOOR_TOP_M - 0.19) as f32;
        let wall = camera
            .pixel_to_world(0.0, 64.0, obs.depth_m[64 * 128] as f64)
            .unwrap();
        assert!(wall.y < -0.42 && wall.y > -0.425, "{wall}");
        let lands = |x, y| lands_on_an_object(&obs, &camera, &ImageGrasp::new(x, y, 0.0));
        assert!(lands(64.0, 64.0));
        assert!(!lands(30.0, 64.0), "the bare floor");
        assert!(!lands(0.0, 64.0), "the wall's face");
        assert!(!lands(0.0, 0.0), "outside the tote");
    }

    #[test]
    fn a_pick_on_a_box_edge_moves_to_the_middle_of_its_top() {
        let camera = Camera::homework_top_down();
        // A box 9 x 9 px (about 6 cm) standing 7 cm tall, its middle at (64, 64).
        let obs = scene(&camera, &[((60, 68, 60, 68), 0.07)]);
        for angle_deg in [0.0, 45.0, 90.0, 157.5] {
            let edge = ImageGrasp::new(64.0, 60.0, angle_deg);
            let moved = centred_on_surface(&obs, &camera, &edge, &gripper()).unwrap();
            assert!(
                (moved.x - 64.0).abs() <= 0.6 && (moved.y - 64.0).abs() <= 0.6,
                "{angle_deg} deg: {moved:?}"
            );
            assert_eq!(moved.angle_deg, angle_deg);
        }
    }

    #[test]
    fn a_lying_can_is_centred_on_its_crown_not_on_its_visible_side() {
        let camera = Camera::homework_top_down();
        // A can lying along image y (rows 44 to 84), its crown on column 64; the camera sees its
        // flank down to column 61 on one side and only to column 66 on the other (heights in m).
        let profile = [
            (61, 0.072),
            (62, 0.078),
            (63, 0.0815),
            (64, 0.082),
            (65, 0.0815),
            (66, 0.078),
        ];
        let boxes: Vec<ImageBox> = (profile.iter())
            .map(|&(x, h)| ((x, x, 44, 84), h))
            .collect();
        let obs = scene(&camera, &boxes);
        // Closing across the can (image x), picked a pixel off its crown.
        let moved =
            centred_on_surface(&obs, &camera, &ImageGrasp::new(63.0, 64.0, 0.0), &gripper())
                .unwrap();
        assert!((moved.x - 64.0).abs() <= 0.3, "{moved:?}");
        assert!((moved.y - 64.0).abs() <= 0.6, "{moved:?}");
    }

    #[test]
    fn a_neighbour_across_a_drop_does_not_pull_the_pick() {
        let camera = Camera::homework_top_down();
        // The box at (64, 64) and a taller one touching its right side: the step between their
        // tops (3 cm) splits them, so the middle of the first box's top stays where it is.
        let obs = scene(
            &camera,
            &[((60, 68, 60, 68), 0.07), ((69, 75, 58, 70), 0.10)],
        );
        let middle = ImageGrasp::new(64.0, 64.0, 0.0);
        let moved = centred_on_surface(&obs, &camera, &middle, &gripper()).unwrap();
        assert!(
            (moved.x - 64.0).abs() <= 0.6 && (moved.y - 64.0).abs() <= 0.6,
            "{moved:?}"
        );
    }

    #[test]
    fn the_floor_has_no_surface_and_a_long_top_keeps_the_pick_along_it() {
        let camera = Camera::homework_top_down();
        // A bar 41 px long (about 0.3 m) and 5 px wide along x.
        let obs = scene(&camera, &[((44, 84, 62, 66), 0.03)]);
        assert!(
            centred_on_surface(&obs, &camera, &ImageGrasp::new(20.0, 20.0, 0.0), &gripper())
                .is_none()
        );
        // Closing across the bar (image y is the closing line at 90 deg): picked a pixel off its
        // middle line, it moves onto the middle line and stays where it was along the bar.
        let off = ImageGrasp::new(70.0, 63.0, 90.0);
        let moved = centred_on_surface(&obs, &camera, &off, &gripper()).unwrap();
        assert!(
            (moved.x - 70.0).abs() <= 0.6 && (moved.y - 64.0).abs() <= 0.6,
            "{moved:?}"
        );
    }
}
