//! Automatic grasp labels from ground truth (the rendered mask and depth): grasps of the kind a person
//! clicks, across the narrow side of an object's visible top, within the gripper's opening.

use crate::geometry::camera::Camera;
use crate::geometry::grasp::{BIN_DEG, ImageGrasp, ROTATION_BINS, bin_angle_deg};
use crate::geometry::observation::Observation;
use crate::scene::GripperGeometry;
use crate::scene::workcell::Tote;

/// Widest top section the oracle will try to close on (m): the jaw opens 0.085 m, less a millimetre
/// a side, so a 0.077 m foam brick lying flat fits (it can stay wedged in the open jaw if it turns
/// a few degrees in the carry: 0.077 cos 5 + 0.092 sin 5 degrees is 0.085 m).
pub const MAX_GRASP_WIDTH_M: f64 = 0.083;
/// Widest section of a part below a top too wide for the jaw (m): narrower, since chords across the
/// edge of a wide top (a can's lid) are short too, and pads there only push the object.
pub const MAX_PART_GRASP_WIDTH_M: f64 = 0.075;
/// Pixels within this depth of the object's nearest point count as its top (m); the sides that
/// perspective shows below the top are left out of widths.
pub const TOP_BAND_M: f64 = 0.025;

/// Depth of the band of an object's highest points whose centroid centres the grasp (m).
pub const TOP_CENTROID_BAND_M: f64 = 0.006;
/// Least room the oracle leaves between each open pad and what it closes round (m), beyond the
/// half-pixel it adds to the measured width: a 0.079 m chips can leaves the 0.085 m jaw 3 mm a side.
pub const PAD_ROOM_M: f64 = 0.001;

/// Steepest outline the pads may meet (degrees from square to the closing direction): inside the
/// friction cone of the softest pair (atan 0.8 is 39 degrees), with room for pixel steps. Beyond it a
/// pad meets a corner or the flank of a round object and squeezes it out of the jaw.
pub const MAX_CONTACT_ANGLE_DEG: f64 = 30.0;
/// How far to either side of the grasp line the outline's slope is read (pixels; the pads are 22 mm,
/// about 2.5 px, wide at the tote's depth).
pub const OUTLINE_PROBE_PX: f64 = 1.5;
/// Least height of the object's top above the pads' lower edge (m) for a grasp that squeezes.
pub const MIN_PAD_CONTACT_HEIGHT_M: f64 = 0.008;
/// A top that fills less of the rectangle it spans is hollow (a disc fills 0.79, a clamp's C about
/// half).
pub const SOLID_FILL: f64 = 0.7;
/// Added to the cost of a grasp whose pads do not meet the outline square or touch only a sliver:
/// more than any other grasp's cost (a section penalty of 5, a position on the object, at most 9
/// for misalignment and 1.6 for width), so these come last.
pub const NOT_SQUARE_COST: f64 = 100.0;

/// How the oracle searches for grasps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Search {
    /// Keep only grasps whose descending gripper clears everything the depth image shows.
    pub check_clearance: bool,
    /// Besides the 8 rotation bins, close exactly across the object's long axis (the robot turns its
    /// wrist to any angle; a 0.077 m foam brick fits the 0.085 m jaw only within a few degrees of
    /// square, and the nearest bin can be 11 degrees off). Labels stay on the bins.
    pub free_angle: bool,
    /// The gripper whose footprint must clear the scene and whose pads must fit the object.
    pub gripper: GripperGeometry,
}

/// A proposed grasp with the width it would close across.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    pub grasp: ImageGrasp,
    pub width_m: f64,
    /// Lower is better.
    pub cost: f64,
}

/// Pixels of object `mask_id` as (x, y), keeping only its top band (see [`TOP_BAND_M`]).
fn object_top_pixels(obs: &Observation, mask_id: u32) -> Vec<(f64, f64)> {
    object_top_pixels_within(obs, mask_id, TOP_BAND_M)
}

/// Pixels of object `mask_id` no deeper than `band_m` below its nearest point.
fn object_top_pixels_within(obs: &Observation, mask_id: u32, band_m: f64) -> Vec<(f64, f64)> {
    let w = obs.width as usize;
    let ids: Vec<usize> = (0..obs.mask.len())
        .filter(|&i| obs.mask[i] == mask_id)
        .collect();
    let nearest = ids
        .iter()
        .map(|&i| obs.depth_m[i])
        .fold(f32::INFINITY, f32::min) as f64;
    ids.into_iter()
        .filter(|&i| (obs.depth_m[i] as f64) <= nearest + band_m)
        .map(|i| ((i % w) as f64, (i / w) as f64))
        .collect()
}

/// Angle (degrees, OpenCV: clockwise on screen from +x) of the principal axis of a pixel set.
fn principal_axis_deg(pixels: &[(f64, f64)], centre: (f64, f64)) -> f64 {
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for &(x, y) in pixels {
        let (dx, dy) = (x - centre.0, y - centre.1);
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    0.5 * (2.0 * sxy).atan2(sxx - syy).to_degrees()
}

/// Where the object's section along `angle_deg` begins and ends (pixels along that direction from
/// `point`), over the pixels within `half_slab_px` of the line `across_px` to the side of `point`.
fn chord_px(
    pixels: &[(f64, f64)],
    point: (f64, f64),
    angle_deg: f64,
    across_px: f64,
    half_slab_px: f64,
) -> Option<(f64, f64)> {
    let (s, c) = angle_deg.to_radians().sin_cos();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in pixels {
        let (dx, dy) = (x - point.0, y - point.1);
        let along = dx * c + dy * s;
        let across = -dx * s + dy * c;
        if (across - across_px).abs() <= half_slab_px {
            lo = lo.min(along);
            hi = hi.max(along);
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// Width (pixels) of the object along `angle_deg` through `point`, over a slab 2 px either side.
fn width_px(pixels: &[(f64, f64)], point: (f64, f64), angle_deg: f64) -> f64 {
    chord_px(pixels, point, angle_deg, 0.0, 2.0).map_or(0.0, |(lo, hi)| hi - lo + 1.0)
}

/// Middle of the section along `angle_deg` through `point` (pixels along that direction from
/// `point`): the mean of the middles of the lines one pixel apart across a 2-px slab either side, so
/// the pixel steps of a slanted outline average out.
fn section_mid_px(pixels: &[(f64, f64)], point: (f64, f64), angle_deg: f64) -> Option<f64> {
    let mids: Vec<f64> = (-2..=2)
        .filter_map(|k| chord_px(pixels, point, angle_deg, k as f64, 0.5))
        .map(|(lo, hi)| 0.5 * (lo + hi))
        .collect();
    (!mids.is_empty()).then(|| mids.iter().sum::<f64>() / mids.len() as f64)
}

/// The steepest angle (degrees) between the closing direction and the object's outline where either
/// pad meets it, from the outline's slope between lines [`OUTLINE_PROBE_PX`] to either side: 0 for
/// faces square to the closing direction, near 90 for a pad that would land on a corner or on the
/// flank of a round object far off its centre. A section narrower than the pads (both side lines
/// miss the object: a clamp's jaw, a handle) counts as square; one that ends on one side only (a
/// corner, a flank) counts as 90.
fn contact_angle_deg(pixels: &[(f64, f64)], point: (f64, f64), angle_deg: f64) -> f64 {
    let side = |across: f64| chord_px(pixels, point, angle_deg, across, 0.75);
    match (side(-OUTLINE_PROBE_PX), side(OUTLINE_PROBE_PX)) {
        (None, None) => 0.0,
        (Some(a), Some(b)) => {
            let slope = |d: f64| (d / (2.0 * OUTLINE_PROBE_PX)).atan().to_degrees().abs();
            slope(b.0 - a.0).max(slope(b.1 - a.1))
        }
        _ => 90.0,
    }
}

/// Whether the jaw could close on `top` some way round: its narrowest extent (over directions
/// 11.25 degrees apart, at the depth of its nearest pixel) is at most [`MAX_GRASP_WIDTH_M`] and a
/// pixel. A jaw that closes on a corner of a wider solid top (a can's lid) turns the object square
/// and stalls on it. A hollow top (less than [`SOLID_FILL`] of the rectangle it spans, a clamp's
/// jaws) may still hold a part that fits.
fn top_fits_jaw(obs: &Observation, camera: &Camera, top: &[(f64, f64)]) -> bool {
    let nearest_m = (top.iter())
        .filter_map(|&(x, y)| obs.depth_at(x as i64, y as i64).ok())
        .fold(f32::INFINITY, f32::min) as f64;
    if !nearest_m.is_finite() {
        return false;
    }
    let metres_per_px = nearest_m / camera.intrinsics.fx_px;
    let extent_px = |deg: f64| {
        let (s, c) = deg.to_radians().sin_cos();
        let (lo, hi) = (top.iter()).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            let along = p.0 * c + p.1 * s;
            (lo.min(along), hi.max(along))
        });
        hi - lo + 1.0
    };
    let (narrowest_deg, narrowest_px) = (0..16)
        .map(|k| (k as f64 * 11.25, extent_px(k as f64 * 11.25)))
        .fold((0.0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
    let fill = top.len() as f64 / (narrowest_px * extent_px(narrowest_deg + 90.0));
    (narrowest_px - 1.0) * metres_per_px <= MAX_GRASP_WIDTH_M || fill < SOLID_FILL
}

/// Candidate grasps on object `mask_id`, best first: points along the object's long axis, each closing
/// across it in the nearest rotation bins, kept when the section fits the gripper.
pub fn candidates(
    obs: &Observation,
    camera: &Camera,
    mask_id: u32,
    gripper: &GripperGeometry,
) -> Vec<Candidate> {
    let search = Search {
        check_clearance: true,
        free_angle: false,
        gripper: *gripper,
    };
    candidates_with(obs, camera, mask_id, search)
}

/// [`candidates`], optionally without the gripper-clearance check (a last resort in clutter, where the
/// fingers may shove neighbours aside).
pub fn candidates_with(
    obs: &Observation,
    camera: &Camera,
    mask_id: u32,
    search: Search,
) -> Vec<Candidate> {
    let whole = object_top_pixels_within(obs, mask_id, f64::INFINITY);
    let top = object_top_pixels(obs, mask_id);
    let mut out = Vec::new();
    // First the object's top, unless it is too wide for the jaw every way round (a can's lid): a pad
    // on its corner would only push it. Then, for objects whose top is not graspable (a drill lying
    // on its battery), every part at its own height, at a cost.
    if top_fits_jaw(obs, camera, &top) {
        propose(
            obs,
            camera,
            mask_id,
            &top,
            &whole,
            search,
            (0.0, MAX_GRASP_WIDTH_M),
            |_| top.clone(),
            &mut out,
        );
    }
    if out.len() < 3 {
        let local = |depth_m: f64| -> Vec<(f64, f64)> {
            whole
                .iter()
                .copied()
                .filter(|&(x, y)| {
                    let d = obs
                        .depth_at(x as i64, y as i64)
                        .map(|d| d as f64)
                        .unwrap_or(f64::INFINITY);
                    (d - depth_m).abs() <= TOP_BAND_M
                })
                .collect()
        };
        propose(
            obs,
            camera,
            mask_id,
            &whole,
            &whole,
            search,
            (5.0, MAX_PART_GRASP_WIDTH_M),
            local,
            &mut out,
        );
    }
    out.sort_by(|a, b| a.cost.total_cmp(&b.cost));
    out
}

/// Candidates at points along the long axis of `axis_pixels`; `section(depth)` gives the pixels whose
/// width is measured at a point of that depth; `whole` is the full silhouette for the jam check;
/// each candidate costs at least `penalty`, and sections wider than `max_width_m` are left out.
#[allow(clippy::too_many_arguments)]
fn propose(
    obs: &Observation,
    camera: &Camera,
    mask_id: u32,
    axis_pixels: &[(f64, f64)],
    whole: &[(f64, f64)],
    search: Search,
    (penalty, max_width_m): (f64, f64),
    section: impl Fn(f64) -> Vec<(f64, f64)>,
    out: &mut Vec<Candidate>,
) {
    if axis_pixels.len() < 3 {
        return;
    }
    let n = axis_pixels.len() as f64;
    let centre = (
        axis_pixels.iter().map(|p| p.0).sum::<f64>() / n,
        axis_pixels.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let major = principal_axis_deg(axis_pixels, centre);
    let (ms, mc) = major.to_radians().sin_cos();
    // Points along the long axis (snapped to the nearest object pixel); when none of them gives a
    // square grasp, a 2-px lattice over the whole object (a clamp's jaw off the axis). Each costs its
    // distance from the centre in 3-px steps.
    let mut points: Vec<((f64, f64), f64)> = Vec::new();
    for step in [0i32, -1, 1, -2, 2, -3, 3, -4, 4, -6, 6, -8, 8] {
        let target = (
            centre.0 + 3.0 * step as f64 * mc,
            centre.1 + 3.0 * step as f64 * ms,
        );
        let &(px, py) = axis_pixels
            .iter()
            .min_by(|a, b| {
                let da = (a.0 - target.0).powi(2) + (a.1 - target.1).powi(2);
                let db = (b.0 - target.0).powi(2) + (b.1 - target.1).powi(2);
                da.total_cmp(&db)
            })
            .expect("axis_pixels is not empty");
        if (px - target.0).powi(2) + (py - target.1).powi(2) > 9.0 {
            continue; // off the object (e.g. a bent banana's chord)
        }
        points.push(((px, py), step.unsigned_abs() as f64));
    }
    let distance = |p: &(f64, f64)| ((p.0 - centre.0).powi(2) + (p.1 - centre.1).powi(2)).sqrt();
    let mut lattice: Vec<((f64, f64), f64)> = (axis_pixels.iter())
        .filter(|p| p.0 as i64 % 2 == 0 && p.1 as i64 % 2 == 0)
        .map(|p| (*p, 0.5 + distance(p) / 3.0))
        .collect();
    lattice.sort_by(|a, b| a.1.total_cmp(&b.1));
    let first = out.len();
    // Only on the top: off the top, lattice points fall on flanks seen in perspective.
    let lattice_too = penalty == 0.0;
    for (pass, points) in [points, lattice].into_iter().enumerate() {
        let square_found = out[first..]
            .iter()
            .any(|c| c.cost < penalty + NOT_SQUARE_COST);
        if pass == 1 && (square_found || !lattice_too) {
            break;
        }
        for ((px, py), position_cost) in points {
            let Ok(depth) = obs.depth_at(px as i64, py as i64) else {
                continue;
            };
            let pixels = section(depth as f64);
            let metres_per_px = depth as f64 / camera.intrinsics.fx_px;
            let across = major + 90.0;
            // Every rotation, nearest to across the long axis first: a round object has no long axis,
            // and a box may fit the jaw both ways.
            let exact = search.free_angle.then_some(across.rem_euclid(180.0));
            let bins = [0i32, 1, -1, 2, -2, 3, -3, 4].map(|offset_bins| {
                let nearest = ((across.rem_euclid(180.0) / BIN_DEG).round() as i32 + offset_bins)
                    .rem_euclid(ROTATION_BINS as i32);
                bin_angle_deg(nearest as usize)
            });
            for angle in exact.into_iter().chain(bins) {
                // The fingers close symmetrically: centre the grasp on the section, not on the axis.
                let Some((lo, hi)) = chord_px(&pixels, (px, py), angle, 0.0, 2.0) else {
                    continue;
                };
                let (s, c) = angle.to_radians().sin_cos();
                // The middle of the image section, sub-pixel: where the checks on the section below
                // look, before [`centred_in_world`] moves the grasp to the object's middle.
                let mid = section_mid_px(&pixels, (px, py), angle).unwrap_or(0.5 * (lo + hi));
                let (cx, cy) = (px + mid * c, py + mid * s);
                let (px, py) = (cx.round(), cy.round());
                // The centre of a hollow section (a clamp's jaws) can be off the object.
                if !pixels.contains(&(px, py)) {
                    continue;
                }
                if out.iter().any(|c| {
                    c.grasp.x.round() == px && c.grasp.y.round() == py && c.grasp.angle_deg == angle
                }) {
                    continue;
                }
                let width_m = width_px(&pixels, (px, py), angle) * metres_per_px;
                if width_m > max_width_m || width_m <= 0.0 {
                    continue;
                }
                // A pad on a corner or a flank squeezes the object out unless it turns square in the
                // jaw: such grasps come after every square one.
                let square = contact_angle_deg(&pixels, (px, py), angle) <= MAX_CONTACT_ANGLE_DEG;
                let Ok(depth) = obs.depth_at(px as i64, py as i64) else {
                    continue;
                };
                // Pads that would touch only a sliver of a thin part (a scissors blade on the floor)
                // push it down and away instead of squeezing it.
                let square = square
                    && pad_contact_height_m(camera, (px, py), angle, depth as f64, &search.gripper)
                        .is_some_and(|h| h >= MIN_PAD_CONTACT_HEIGHT_M);
                // The whole silhouette (sides in perspective, about a pixel each) must fit the open jaw too:
                // a lying can whose top band is narrow can still be too fat to let go of.
                if width_px(whole, (px, py), angle) * metres_per_px
                    > max_width_m + 2.0 * metres_per_px
                {
                    continue;
                }
                // Centre the pads on the object as it stands in the world, and leave both room to
                // come down beside it.
                let Some(((cx, cy), round_m)) = centred_in_world(
                    obs,
                    camera,
                    mask_id,
                    (cx, cy),
                    angle,
                    depth as f64,
                    &search.gripper,
                ) else {
                    continue;
                };
                if round_m > 2.0 * (search.gripper.finger_travel_m - PAD_ROOM_M) {
                    continue;
                }
                let Ok(depth) = obs.depth_at(cx.round() as i64, cy.round() as i64) else {
                    continue;
                };
                if obs.mask_at(cx.round() as i64, cy.round() as i64).ok() != Some(mask_id) {
                    continue;
                }
                if search.check_clearance
                    && !clear_of_gripper(
                        obs,
                        camera,
                        (cx, cy),
                        angle,
                        depth as f64,
                        &search.gripper,
                    )
                {
                    continue;
                }
                let misalignment = ((angle - across + 90.0).rem_euclid(180.0) - 90.0).abs();
                let cost = penalty
                    + if square { 0.0 } else { NOT_SQUARE_COST }
                    + position_cost
                    + misalignment / 10.0
                    + width_m * 20.0;
                out.push(Candidate {
                    grasp: ImageGrasp::new(cx, cy, angle),
                    width_m,
                    cost,
                });
            }
        }
    }
}

/// The oracle's pick: the object, its candidates (best first) and which of them it takes.
#[derive(Debug, Clone, PartialEq)]
pub struct OraclePick {
    pub mask_id: u32,
    pub candidates: Vec<Candidate>,
    pub taken: usize,
}

impl OraclePick {
    pub fn candidate(&self) -> Candidate {
        self.candidates[self.taken]
    }
}

/// The oracle's next pick in a cluttered tote: among objects with a feasible candidate, those it failed
/// on least come first, then the one whose top is highest (least likely to be buried); on an object that
/// failed `k` times it takes its `k`-th candidate (wrapping round). `failures[id]` counts failures on
/// mask id `id`. An object with no grasp that clears the gripper takes one that does not, ranked as
/// if it had failed once more: a boxed-in object gets its turn before the oracle spends attempt
/// after attempt on objects that do not fit the jaw.
/// `free_angle` as in [`Search`].
pub fn next_pick(
    obs: &Observation,
    camera: &Camera,
    failures: &[usize],
    free_angle: bool,
    gripper: &GripperGeometry,
) -> Option<OraclePick> {
    let search = |check_clearance| Search {
        check_clearance,
        free_angle,
        gripper: *gripper,
    };
    best_pick(obs, failures, |id| {
        // Grasps that clear the gripper; else the others, ranked as if the object had failed once
        // more (the fingers may shove a neighbour aside).
        match ranked_candidates(obs, camera, id, search(true)) {
            Some(list) => Some((list, 0)),
            None => ranked_candidates(obs, camera, id, search(false)).map(|list| (list, 1)),
        }
    })
}

/// [`next_pick`] with or without the gripper-clearance check, and no fallback (the homework
/// labeling takes clear candidates only).
pub fn next_pick_with(
    obs: &Observation,
    camera: &Camera,
    failures: &[usize],
    search: Search,
) -> Option<OraclePick> {
    best_pick(obs, failures, |id| {
        ranked_candidates(obs, camera, id, search).map(|list| (list, 0))
    })
}

/// The object to pick among those `list(id)` gives candidates for (with failures to add to its
/// count): those with a square grasp first, then those failed on least, then the highest.
fn best_pick(
    obs: &Observation,
    failures: &[usize],
    list: impl Fn(u32) -> Option<(Vec<Candidate>, usize)>,
) -> Option<OraclePick> {
    let ids: std::collections::BTreeSet<u32> =
        obs.mask.iter().copied().filter(|&m| m != 0).collect();
    let mut best: Option<((bool, usize), f32, OraclePick)> = None;
    for id in ids {
        let Some((list, extra)) = list(id) else {
            continue;
        };
        let failed = failures.get(id as usize).copied().unwrap_or(0);
        let top = object_top_depth_m(obs, id);
        let square = list[0].cost < NOT_SQUARE_COST;
        let key = (!square, failed + extra);
        let better = match &best {
            None => true,
            Some((k, t, _)) => key < *k || (key == *k && top < *t),
        };
        if better {
            let taken = failed % list.len();
            best = Some((
                key,
                top,
                OraclePick {
                    mask_id: id,
                    candidates: list,
                    taken,
                },
            ));
        }
    }
    best.map(|(_, _, pick)| pick)
}

/// Candidates on object `id` that lie over tote 1, best first; `None` when there are none.
fn ranked_candidates(
    obs: &Observation,
    camera: &Camera,
    id: u32,
    search: Search,
) -> Option<Vec<Candidate>> {
    let mut list = candidates_with(obs, camera, id, search);
    // An object outside tote 1 (dropped on the floor between the totes, seen at the image's
    // edge) is lost, not part of the bin: the robot would only push it further.
    list.retain(|c| grasp_is_over_tote_1(obs, camera, &c.grasp));
    (!list.is_empty()).then_some(list)
}

/// Depth of the nearest pixel of object `id` (m).
fn object_top_depth_m(obs: &Observation, id: u32) -> f32 {
    (0..obs.mask.len())
        .filter(|&i| obs.mask[i] == id)
        .map(|i| obs.depth_m[i])
        .fold(f32::INFINITY, f32::min)
}

/// Whether the grasp's point lies over tote 1's floor, between its walls.
fn grasp_is_over_tote_1(obs: &Observation, camera: &Camera, grasp: &ImageGrasp) -> bool {
    obs.world_grasp(camera, grasp)
        .is_ok_and(|w| Tote::One.is_over(&w.position_m))
}

/// How far the surface at the grasp pixel stands above the pads' lower edge once the tool tip is
/// where the grasp sequence puts it (m).
fn pad_contact_height_m(
    camera: &Camera,
    pixel: (f64, f64),
    angle_deg: f64,
    depth_m: f64,
    gripper: &GripperGeometry,
) -> Option<f64> {
    let surface = camera.pixel_to_world(pixel.0, pixel.1, depth_m).ok()?;
    let grasp = ImageGrasp::new(pixel.0, pixel.1, angle_deg);
    let world = camera.image_grasp_to_world(&grasp, depth_m).ok()?;
    Some(surface.z - (gripper.tool_tip_z(world.position_m.z) - gripper.pad_half_height_m))
}

/// Where the grasp sequence puts the tool tip for a grasp, in the world.
pub(crate) struct GraspFrame {
    /// The surface point under the grasp pixel.
    pub(crate) surface: nalgebra::Point3<f64>,
    /// The closing direction and its normal, in the floor plane.
    pub(crate) closing: nalgebra::Vector2<f64>,
    pub(crate) normal: nalgebra::Vector2<f64>,
    /// The tool tip's height (the homework height rule, then the floor guard).
    tip_z_m: f64,
}

impl GraspFrame {
    pub(crate) fn new(
        camera: &Camera,
        pixel: (f64, f64),
        angle_deg: f64,
        depth_m: f64,
        gripper: &GripperGeometry,
    ) -> Option<Self> {
        let surface = camera.pixel_to_world(pixel.0, pixel.1, depth_m).ok()?;
        let grasp = ImageGrasp::new(pixel.0, pixel.1, angle_deg);
        let world = camera.image_grasp_to_world(&grasp, depth_m).ok()?;
        let (s, c) = world.yaw_rad.sin_cos();
        Some(Self {
            surface,
            closing: nalgebra::Vector2::new(c, s),
            normal: nalgebra::Vector2::new(-s, c),
            tip_z_m: gripper.tool_tip_z(world.position_m.z),
        })
    }
}

/// Every pixel within `reach_m` (in the floor plane) of the grasp, as world points, with how far
/// each lies along and across the closing direction from the surface point under the grasp (m).
/// Work in the world, not the image: the side of a tall object seen in perspective lies pixels
/// away from its top in the image but under it in the world.
fn world_points_near(
    obs: &Observation,
    camera: &Camera,
    pixel: (f64, f64),
    depth_m: f64,
    frame: &GraspFrame,
    reach_m: f64,
) -> Vec<(u32, nalgebra::Point3<f64>, f64, f64)> {
    let GraspFrame {
        surface,
        closing,
        normal,
        ..
    } = frame;
    // The nearest surface the camera could see is well above the grasp's: pixels are smallest there.
    let m_per_px = (0.5 * depth_m) / camera.intrinsics.fx_px;
    let reach_px = (reach_m / m_per_px).ceil() as i64 + 1;
    let (x0, y0) = (pixel.0.round() as i64, pixel.1.round() as i64);
    let mut out = Vec::new();
    for y in y0 - reach_px..=y0 + reach_px {
        for x in x0 - reach_px..=x0 + reach_px {
            let (Ok(d), Ok(id)) = (obs.depth_at(x, y), obs.mask_at(x, y)) else {
                continue;
            };
            let Ok(p) = camera.pixel_to_world(x as f64, y as f64, d as f64) else {
                continue;
            };
            let offset = nalgebra::Vector2::new(p.x - surface.x, p.y - surface.y);
            if offset.norm() <= reach_m {
                out.push((id, p, offset.dot(closing), offset.dot(normal)));
            }
        }
    }
    out
}

/// The grasp on object `mask_id` moved along its closing direction to the middle of what the open
/// pads would close round, measured in the world from the object's visible points above the pads'
/// lower edge within a pad's width of the closing line; with the width the pads must clear (m).
///
/// The middle is the centroid of the object's highest points there (its top within
/// [`TOP_CENTROID_BAND_M`]): a lid, a lying can's crown or a box's face lies symmetric about the
/// middle and is never hidden, while the side of a can facing away from the camera is, so the
/// extremes of what is visible would put the far pad on it. The width is twice the farther
/// visible extreme from that middle, plus half the spacing of the points (a pixel, 5 to 9 mm).
/// `None` when the grasp has no usable pixel.
pub fn centred_in_world(
    obs: &Observation,
    camera: &Camera,
    mask_id: u32,
    pixel: (f64, f64),
    angle_deg: f64,
    depth_m: f64,
    gripper: &GripperGeometry,
) -> Option<((f64, f64), f64)> {
    let (pixel, depth_m) =
        centred_across(obs, camera, mask_id, pixel, angle_deg, depth_m, gripper)?;
    let frame = GraspFrame::new(camera, pixel, angle_deg, depth_m, gripper)?;
    let pad_bottom = frame.tip_z_m - gripper.pad_half_height_m;
    let camera_from_world = camera.camera_from_world();
    let points: Vec<(f64, f64, f64)> =
        world_points_near(obs, camera, pixel, depth_m, &frame, gripper.finger_outer_m)
            .into_iter()
            .filter(|&(id, p, _, across)| {
                id == mask_id && p.z > pad_bottom && across.abs() <= gripper.pad_width_m / 2.0
            })
            .map(|(_, p, along, _)| (p.z, along, (camera_from_world * p).z))
            .collect();
    let crown = crown(points.iter().map(|p| (p.0, p.1)));
    if crown.is_empty() {
        return None;
    }
    let mid = crown.iter().sum::<f64>() / crown.len() as f64;
    let half_m = (points.iter()).fold(0.0f64, |h, p| h.max((p.1 - mid).abs()));
    let spacing_m = (points.iter()).fold(0.0f64, |s, p| s.max(p.2 / camera.intrinsics.fx_px));
    let centre = nalgebra::Point3::new(
        frame.surface.x + mid * frame.closing.x,
        frame.surface.y + mid * frame.closing.y,
        frame.surface.z,
    );
    let moved = camera.world_to_pixel(&centre).ok()?;
    Some(((moved.x, moved.y), 2.0 * half_m + 0.5 * spacing_m))
}

/// Of `(height, value)` pairs, the values of those within [`TOP_CENTROID_BAND_M`] of the highest.
pub(crate) fn crown(points: impl Iterator<Item = (f64, f64)> + Clone) -> Vec<f64> {
    let top_z = points
        .clone()
        .map(|p| p.0)
        .fold(f64::NEG_INFINITY, f64::max);
    points
        .filter(|p| p.0 >= top_z - TOP_CENTROID_BAND_M)
        .map(|p| p.1)
        .collect()
}

/// Largest sideways move [`centred_across`] makes (m): enough for a ball's crown seen a pixel or two
/// off, too little to walk off a top.
pub const MAX_ACROSS_SHIFT_M: f64 = 0.015;

/// `pixel` moved across the closing line onto the middle of a compact top (a ball's crown, a
/// standing can's lid) whose highest points lie wholly within the fingers' reach to either side,
/// with the depth there. Pads that close off a round object's middle meet it on a slant and push
/// it sideways (into a tote wall, up which it then rolls in the lift). A top that runs on beyond
/// the reach (a bar closed across) stays where it is: the oracle chooses where along it to grasp.
fn centred_across(
    obs: &Observation,
    camera: &Camera,
    mask_id: u32,
    pixel: (f64, f64),
    angle_deg: f64,
    depth_m: f64,
    gripper: &GripperGeometry,
) -> Option<((f64, f64), f64)> {
    let frame = GraspFrame::new(camera, pixel, angle_deg, depth_m, gripper)?;
    let reach_m = gripper.finger_outer_m;
    let points: Vec<(f64, f64)> = world_points_near(obs, camera, pixel, depth_m, &frame, reach_m)
        .into_iter()
        .filter(|&(id, ..)| id == mask_id)
        .map(|(_, p, _, across)| (p.z, across))
        .collect();
    let crown = crown(points.iter().copied());
    let unchanged = Some((pixel, depth_m));
    // A pixel's spacing short of the reach: a crown cut off by it is not compact.
    let edge_m = reach_m - 2.0 * depth_m / camera.intrinsics.fx_px;
    if crown.is_empty() || crown.iter().any(|a| a.abs() > edge_m) {
        return unchanged;
    }
    let shift_m = crown.iter().sum::<f64>() / crown.len() as f64;
    if shift_m.abs() > MAX_ACROSS_SHIFT_M {
        return unchanged;
    }
    let centre = nalgebra::Point3::new(
        frame.surface.x + shift_m * frame.normal.x,
        frame.surface.y + shift_m * frame.normal.y,
        frame.surface.z,
    );
    let moved = camera.world_to_pixel(&centre).ok()?;
    let (x, y) = (moved.x.round() as i64, moved.y.round() as i64);
    match (obs.mask_at(x, y), obs.depth_at(x, y)) {
        (Ok(id), Ok(depth)) if id == mask_id => Some(((moved.x, moved.y), depth as f64)),
        _ => unchanged,
    }
}

/// Whether the descending gripper clears everything the depth image shows: nothing under the palm rail
/// reaches it, and nothing where the open fingers come down stands above the pads' lower edge.
pub fn clear_of_gripper(
    obs: &Observation,
    camera: &Camera,
    pixel: (f64, f64),
    angle_deg: f64,
    depth_m: f64,
    gripper: &GripperGeometry,
) -> bool {
    let Some(frame) = GraspFrame::new(camera, pixel, angle_deg, depth_m, gripper) else {
        return false;
    };
    let tip_z = frame.tip_z_m;
    let palm_bottom = tip_z + gripper.palm_above_tip_m - 0.005;
    let finger_bottom = tip_z - gripper.pad_half_height_m + 0.01;
    let (rail_half_length, rail_half_width) = (
        gripper.palm_bottom_length_m / 2.0,
        gripper.palm_bottom_width_m / 2.0,
    );
    let reach_m = rail_half_length.hypot(rail_half_width);
    let points = world_points_near(obs, camera, pixel, depth_m, &frame, reach_m);
    points.into_iter().all(|(_, p, along, across)| {
        let under_rail = along.abs() <= rail_half_length && across.abs() <= rail_half_width;
        let under_finger = (gripper.finger_travel_m..=gripper.finger_outer_m)
            .contains(&along.abs())
            && across.abs() <= gripper.pad_width_m / 2.0;
        !(under_rail && p.z > palm_bottom || under_finger && p.z > finger_bottom)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shipped gripper's dimensions, read from its URDF.
    fn gripper() -> GripperGeometry {
        GripperGeometry::shipped()
    }

    fn no_clearance() -> Search {
        Search {
            check_clearance: false,
            free_angle: false,
            gripper: gripper(),
        }
    }

    /// A 128 x 128 observation with these masks and depths (black RGB).
    fn observation(mask: Vec<u32>, depth_m: Vec<f32>) -> Observation {
        Observation {
            width: 128,
            height: 128,
            rgb: vec![0; 128 * 128 * 3],
            depth_m,
            mask,
        }
    }

    fn bar(angle_deg: f64) -> Observation {
        // A 40 x 6 px bar centred at (64, 64), long axis at `angle_deg`, 5 cm proud of the floor.
        let (s, c) = angle_deg.to_radians().sin_cos();
        object(
            |x, y| {
                let (dx, dy) = (x - 64.0, y - 64.0);
                (dx * c + dy * s).abs() <= 20.0 && (-dx * s + dy * c).abs() <= 3.0
            },
            0.645,
        )
    }

    #[test]
    fn closes_across_the_long_axis() {
        let camera = Camera::homework_top_down();
        for (long_axis, expected_bin) in [(0.0, 4usize), (90.0, 0), (45.0, 6), (135.0, 2)] {
            let c = candidates(&bar(long_axis), &camera, 1, &gripper());
            assert!(!c.is_empty());
            let best = c[0].grasp;
            assert_eq!(
                best.nearest_bin(),
                expected_bin,
                "bar at {long_axis}: {best:?}"
            );
            assert!(
                (best.x - 64.0).abs() <= 1.0 && (best.y - 64.0).abs() <= 1.0,
                "{best:?}"
            );
            // 7 px across at 0.645 m depth is about 6 cm.
            assert!(c[0].width_m < 0.07, "{}", c[0].width_m);
            // A bar 41 px long is about 0.35 m: never closed along its length.
            assert!(c.iter().all(|k| k.width_m < MAX_GRASP_WIDTH_M));
        }
    }

    /// An observation with one object (mask 1) where `inside(x, y)` holds, its top at `top_depth_m`
    /// above a floor at depth 0.695 (the tote floor's top seen from the homework camera).
    fn object(inside: impl Fn(f64, f64) -> bool, top_depth_m: f32) -> Observation {
        let mut mask = vec![0u32; 128 * 128];
        let mut depth_m = vec![0.695f32; 128 * 128];
        for y in 0..128 {
            for x in 0..128 {
                if inside(x as f64, y as f64) {
                    mask[y * 128 + x] = 1;
                    depth_m[y * 128 + x] = top_depth_m;
                }
            }
        }
        observation(mask, depth_m)
    }

    #[test]
    fn grasps_on_a_disc_pass_near_its_centre() {
        // A disc of radius 8 px (about 31 mm at depth 0.3 m). A line at distance d from the centre
        // meets the outline at asin(d / r) from square, so square grasps keep d <= r sin 30 = 4 px
        // (plus a pixel of outline steps).
        let (cx, cy, r) = (64.0, 64.0, 8.0);
        let disc = object(|x, y| (x - cx).powi(2) + (y - cy).powi(2) <= r * r, 0.3);
        let c = candidates(&disc, &Camera::homework_top_down(), 1, &gripper());
        assert!(!c.is_empty());
        let best = c[0].grasp;
        assert!(
            (best.x - cx).abs() <= 1.0 && (best.y - cy).abs() <= 1.0,
            "{best:?}"
        );
        let square: Vec<_> = c.iter().filter(|k| k.cost < NOT_SQUARE_COST).collect();
        assert!(square.len() >= 4, "{} square of {}", square.len(), c.len());
        for k in square {
            let (s, co) = k.grasp.angle_deg.to_radians().sin_cos();
            let off_line = (-(k.grasp.x - cx) * s + (k.grasp.y - cy) * co).abs();
            let along = ((k.grasp.x - cx) * co + (k.grasp.y - cy) * s).abs();
            assert!(
                off_line <= 0.5 * r + 1.0,
                "{k:?}: {off_line} px off the centre"
            );
            // Centred on the chord: the pads are equally far from the outline.
            assert!(along <= 1.0, "{k:?}: {along} px along the closing axis");
        }
        // Grasps at the flank are still proposed, after every square one.
        assert!(c.iter().any(|k| k.cost >= NOT_SQUARE_COST));
    }

    #[test]
    fn grasps_across_a_corner_come_after_square_ones() {
        // A 10 x 40 px bar at 45 degrees and depth 0.3 m (39 x 156 mm): across it is square; the
        // rotation bins along it cut its corners and its ends.
        let bar45 = object(
            |x, y| {
                let (dx, dy) = (x - 64.0, y - 64.0);
                let along = (dx + dy) / 2f64.sqrt();
                let across = (dy - dx) / 2f64.sqrt();
                along.abs() <= 20.0 && across.abs() <= 5.0
            },
            0.3,
        );
        let c = candidates(&bar45, &Camera::homework_top_down(), 1, &gripper());
        for k in c.iter().filter(|k| k.cost < NOT_SQUARE_COST) {
            let misaligned = ((k.grasp.angle_deg - 135.0 + 90.0).rem_euclid(180.0) - 90.0).abs();
            assert!(misaligned <= 22.5 + 1e-9, "{k:?} is not across the bar");
        }
        assert_eq!(c[0].grasp.angle_deg, 135.0, "{:?}", c[0]);
    }

    #[test]
    fn a_part_lower_than_the_pads_reach_is_not_squeezed() {
        // A blade 3 mm tall on the floor: the pads stop 3 mm above the floor, so they would touch
        // nothing of it (it is still proposed, last).
        let blade = object(
            |x, y| (x - 64.0).abs() <= 12.0 && (y - 64.0).abs() <= 2.0,
            0.692,
        );
        let c = candidates(&blade, &Camera::homework_top_down(), 1, &gripper());
        assert!(!c.is_empty());
        assert!(c.iter().all(|k| k.cost >= NOT_SQUARE_COST), "{:?}", c[0]);
        // The same outline 5 cm tall is squeezed.
        let block = object(
            |x, y| (x - 64.0).abs() <= 12.0 && (y - 64.0).abs() <= 2.0,
            0.645,
        );
        let c = candidates(&block, &Camera::homework_top_down(), 1, &gripper());
        assert!(c[0].cost < NOT_SQUARE_COST, "{:?}", c[0]);
    }

    #[test]
    fn a_lid_wider_than_the_jaw_every_way_has_no_grasp() {
        // A can's lid 0.099 m across at depth 0.645 m (8.45 mm a pixel: radius 5.9 px): chords near
        // its rim are short, but a jaw closing there only pushes the can.
        let camera = Camera::homework_top_down();
        let lid = object(
            |x, y| (x - 64.0).powi(2) + (y - 64.0).powi(2) <= 5.9f64.powi(2),
            0.645,
        );
        let c = candidates_with(&lid, &camera, 1, no_clearance());
        assert!(c.is_empty(), "{c:?}");
        // A lid 0.06 m across fits.
        let small = object(
            |x, y| (x - 64.0).powi(2) + (y - 64.0).powi(2) <= 3.6f64.powi(2),
            0.645,
        );
        assert!(!candidates(&small, &camera, 1, &gripper()).is_empty());
        // A hollow outline as wide as the big lid (a clamp's C, 2-px jaws) still has grasps on a jaw.
        let clamp = object(
            |x, y| {
                let (dx, dy) = (x - 64.0, y - 64.0);
                let outer = dx.abs() <= 5.0 && dy.abs() <= 5.0;
                let gap = dx > -4.0 && dy.abs() < 4.0;
                outer && !gap
            },
            0.645,
        );
        let c = candidates_with(&clamp, &camera, 1, no_clearance());
        assert!(c.iter().any(|k| k.cost < NOT_SQUARE_COST), "{c:?}");
    }

    #[test]
    fn objects_outside_tote_1_are_not_picked() {
        // The homework camera sees about 0.58 m either side of tote 1's centre at floor depth; the
        // tote's inner walls are 0.3175 m and 0.425 m from it. A block in the image's corner lies on
        // the floor outside the tote.
        let camera = Camera::homework_top_down();
        let block = |cx: f64, cy: f64| {
            object(
                move |x, y| (x - cx).abs() <= 2.0 && (y - cy).abs() <= 2.0,
                0.645,
            )
        };
        assert!(next_pick(&block(64.0, 64.0), &camera, &[], false, &gripper()).is_some());
        assert!(next_pick(&block(3.0, 3.0), &camera, &[], false, &gripper()).is_none());
        assert!(next_pick(&block(64.0, 2.0), &camera, &[], false, &gripper()).is_none());
    }

    /// The homework camera's view of a standing can (mask 1) of radius `r` and top height `top_z`
    /// on the tote floor at world `(cx, cy)`, by casting a ray through every pixel: its lid, the
    /// side the camera sees in perspective, and the floor.
    fn standing_can(camera: &Camera, (cx, cy): (f64, f64), r: f64, top_z: f64) -> Observation {
        use nalgebra::Point2;
        let floor_z = crate::scene::workcell::TOTE_FLOOR_TOP_M;
        let (mut mask, mut depth_m) = (vec![0u32; 128 * 128], vec![0f32; 128 * 128]);
        for y in 0..128 {
            for x in 0..128 {
                let pixel = Point2::new(x as f64, y as f64);
                let (a, b) = (camera.unproject(pixel, 0.1), camera.unproject(pixel, 1.0));
                let d = b - a;
                let at = |t: f64| a + d * t;
                let off =
                    |p: &nalgebra::Point3<f64>| ((p.x - cx).powi(2) + (p.y - cy).powi(2)).sqrt();
                let lid = at((top_z - a.z) / d.z);
                // The side: the nearer root of |a.xy + t d.xy - c| = r.
                let (ox, oy) = (a.x - cx, a.y - cy);
                let qa = d.x * d.x + d.y * d.y;
                let qb = 2.0 * (ox * d.x + oy * d.y);
                let qc = ox * ox + oy * oy - r * r;
                let side = (qb * qb - 4.0 * qa * qc >= 0.0)
                    .then(|| at((-qb - (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa)))
                    .filter(|p| (floor_z..=top_z).contains(&p.z));
                let (hit, id) = if off(&lid) <= r {
                    (lid, 1)
                } else if let Some(p) = side {
                    (p, 1)
                } else {
                    (at((floor_z - a.z) / d.z), 0)
                };
                mask[y * 128 + x] = id;
                depth_m[y * 128 + x] = (camera.camera_from_world() * hit).z as f32;
            }
        }
        observation(mask, depth_m)
    }

    #[test]
    fn grasps_centre_on_a_can_seen_in_perspective() {
        // A can (radius 0.025 m, 0.15 m tall) 0.3 m off the camera's axis: the image shows its side
        // beside the lid, toward the image centre, so the middle of what the image shows is off the
        // can's axis (the section's middle in the image misses it by about 5 mm); the grasp must not
        // be.
        let camera = Camera::homework_top_down();
        let centre = (0.5 + 0.3, 0.0);
        let top_z = crate::scene::workcell::TOTE_FLOOR_TOP_M + 0.15;
        let obs = standing_can(&camera, centre, 0.025, top_z);
        let seen: Vec<(f64, f64)> = (0..obs.mask.len())
            .filter(|&i| obs.mask[i] == 1)
            .map(|i| ((i % 128) as f64, (i / 128) as f64))
            .collect();
        let n = seen.len() as f64;
        let image_middle = (
            seen.iter().map(|p| p.0).sum::<f64>() / n,
            seen.iter().map(|p| p.1).sum::<f64>() / n,
        );
        let axis_px = camera
            .world_to_pixel(&nalgebra::Point3::new(centre.0, centre.1, top_z))
            .unwrap();
        assert!(
            (image_middle.0 - axis_px.x).hypot(image_middle.1 - axis_px.y) > 0.5,
            "the side should show: {image_middle:?} against the lid's centre {axis_px:?}"
        );
        let c = candidates(&obs, &camera, 1, &gripper());
        assert!(!c.is_empty());
        for k in c.iter().filter(|k| k.cost < NOT_SQUARE_COST) {
            let depth = obs
                .depth_at(k.grasp.x.round() as i64, k.grasp.y.round() as i64)
                .unwrap();
            let world = camera.image_grasp_to_world(&k.grasp, depth as f64).unwrap();
            let (s, co) = world.yaw_rad.sin_cos();
            let (dx, dy) = (world.position_m.x - centre.0, world.position_m.y - centre.1);
            let along = (dx * co + dy * s).abs();
            assert!(
                along <= 0.003,
                "{k:?}: {along} m off the axis along the closing direction"
            );
        }
    }

    #[test]
    fn a_free_angle_closes_square_on_a_box_between_bins() {
        // A 0.06 x 0.09 m box top at depth 0.645 m (8.45 mm a pixel), its short side 11.25 degrees
        // from the nearest rotation bins: closing on a bin spans 0.06 cos 11.25 + 0.09 sin 11.25 =
        // 0.076 m, closing square 0.06 m.
        let camera = Camera::homework_top_down();
        let (s, c) = (11.25f64).to_radians().sin_cos();
        let (half_w, half_l) = (0.03 / 0.00845, 0.045 / 0.00845);
        let brick = object(
            |x, y| {
                let (dx, dy) = (x - 64.0, y - 64.0);
                (dx * c + dy * s).abs() <= half_w && (-dx * s + dy * c).abs() <= half_l
            },
            0.645,
        );
        let search = |free_angle| Search {
            check_clearance: true,
            free_angle,
            gripper: gripper(),
        };
        let on_bins = candidates_with(&brick, &camera, 1, search(false));
        let free = candidates_with(&brick, &camera, 1, search(true));
        let (bin_best, free_best) = (on_bins[0], free[0]);
        assert!(
            (free_best.grasp.angle_deg - 11.25).abs() < 5.0,
            "{free_best:?}"
        );
        assert!(free_best.cost < NOT_SQUARE_COST, "{free_best:?}");
        assert!(
            free_best.width_m < bin_best.width_m - 0.005,
            "square {free_best:?}, on a bin {bin_best:?}"
        );
        assert!(
            on_bins
                .iter()
                .all(|k| k.grasp.nearest_bin() as f64 * BIN_DEG == k.grasp.angle_deg)
        );
    }

    #[test]
    fn missing_object_gives_no_candidates() {
        assert!(candidates(&bar(0.0), &Camera::homework_top_down(), 2, &gripper()).is_empty());
    }

    #[test]
    fn a_brick_lying_flat_fits_across_its_short_side() {
        // The foam brick lying flat: a 0.077 x 0.092 m top at depth 0.645 m (8.45 mm a pixel). The
        // 0.085 m jaw closes across the 0.077 m side with 4 mm a side to spare.
        let camera = Camera::homework_top_down();
        let (half_w, half_l) = (0.0385 / 0.00845, 0.046 / 0.00845);
        let brick = object(
            |x, y| (x - 64.0).abs() <= half_w && (y - 64.0).abs() <= half_l,
            0.645,
        );
        let c = candidates(&brick, &camera, 1, &gripper());
        let square = c.iter().find(|k| k.cost < NOT_SQUARE_COST);
        let square = square.unwrap_or_else(|| panic!("no square grasp: {c:?}"));
        assert_eq!(square.grasp.angle_deg, 0.0, "{square:?}");
        assert!((square.width_m - 0.077).abs() < 0.01, "{square:?}");
    }

    #[test]
    fn an_object_boxed_in_comes_before_one_that_failed_twice() {
        // Object 1, a 0.03 m cube top, stands between four raised blocks (no object, like the tote's
        // walls): no grasp clears the fingers. Object 2, a bar, is free.
        let camera = Camera::homework_top_down();
        let px = |m: f64| m / 0.00845;
        let (bx, by) = (40.0, 64.0);
        let blocks = [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)]
            .map(|(dx, dy)| (bx + dx * px(0.075), by + dy * px(0.075)));
        let mut mask = vec![0u32; 128 * 128];
        let mut depth_m = vec![0.695f32; 128 * 128];
        for y in 0..128 {
            for x in 0..128 {
                let (fx, fy) = (x as f64, y as f64);
                let i = y * 128 + x;
                if (fx - bx).abs() <= px(0.015) && (fy - by).abs() <= px(0.015) {
                    (mask[i], depth_m[i]) = (1, 0.645);
                } else if (fx - 95.0).abs() <= 20.0 && (fy - 64.0).abs() <= 3.0 {
                    (mask[i], depth_m[i]) = (2, 0.645);
                } else if (blocks.iter())
                    .any(|&(cx, cy)| (fx - cx).powi(2) + (fy - cy).powi(2) <= px(0.055).powi(2))
                {
                    depth_m[i] = 0.58;
                }
            }
        }
        let obs = observation(mask, depth_m);
        let g = gripper();
        let clear = Search {
            check_clearance: true,
            free_angle: false,
            gripper: g,
        };
        assert!(candidates_with(&obs, &camera, 1, clear).is_empty());
        assert!(!candidates_with(&obs, &camera, 1, no_clearance()).is_empty());
        let pick = |failures: &[usize]| next_pick(&obs, &camera, failures, false, &g).unwrap();
        // The free bar first; once it has failed twice, the boxed-in cube (ranked as one failure).
        assert_eq!(pick(&[0, 0, 0]).mask_id, 2);
        assert_eq!(pick(&[0, 0, 2]).mask_id, 1);
        assert_eq!(pick(&[0, 2, 1]).mask_id, 2);
        // The labeling's search takes clear grasps only: never the cube.
        assert_eq!(
            next_pick_with(&obs, &camera, &[0, 0, 2], clear)
                .unwrap()
                .mask_id,
            2
        );
    }

    #[test]
    fn a_compact_top_is_centred_across_the_closing_line_and_a_bar_is_not() {
        // A lid 0.06 m across (3.55 px at 8.45 mm a pixel) centred at (64, 64), the grasp pixel
        // 1.5 px (13 mm) off its middle across a closing line along x: the pads would meet it
        // off its middle.
        let camera = Camera::homework_top_down();
        let g = gripper();
        let lid = object(
            |x, y| (x - 64.0).powi(2) + (y - 64.0).powi(2) <= 3.55f64.powi(2),
            0.645,
        );
        let ((x, y), _) = centred_in_world(&lid, &camera, 1, (64.0, 65.5), 0.0, 0.645, &g).unwrap();
        assert!(
            (x - 64.0).abs() < 0.5 && (y - 64.0).abs() < 0.5,
            "({x}, {y})"
        );
        // A bar closed across, 5 px from its middle along it: where along the bar is the oracle's
        // choice, and stays.
        let bar = bar(0.0);
        let ((x, y), _) =
            centred_in_world(&bar, &camera, 1, (69.0, 64.0), 90.0, 0.645, &g).unwrap();
        assert!(
            (x - 69.0).abs() < 0.5 && (y - 64.0).abs() < 0.5,
            "({x}, {y})"
        );
    }
}
