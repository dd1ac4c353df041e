//! Seeded, non-overlapping upright placement of objects on tote 1's floor (a scene without physics).

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::description::Model;
use super::mesh::Aabb;
use super::workcell::{TOTE_1_CENTRE_M, TOTE_FLOOR_TOP_M, TOTE_OUTER_SIZE_M, TOTE_WALL_M};

/// Bounds of a model's root-link collision geometry (its visuals when it has none) in the root link frame.
pub fn model_aabb(model: &Model) -> Aabb {
    let mut b = Aabb::empty();
    let link = &model.links[model.root];
    if link.collisions.is_empty() {
        for v in &link.visuals {
            b.merge(&v.shape.aabb_at(&v.link_from_visual));
        }
    } else {
        for c in &link.collisions {
            b.merge(&c.shape.aabb_at(&c.link_from_collision));
        }
    }
    b
}

/// Could not stand every object on the floor.
#[derive(Debug, thiserror::Error)]
pub enum PlacementError {
    #[error("could not place object {index} ({name}) without overlap after {tries} tries")]
    NoRoom {
        index: usize,
        name: String,
        tries: usize,
    },
    #[error(
        "object {index} ({name}, {}) has no usable geometry to stand on the floor: its root link's bounds are {bounds}",
        path.display()
    )]
    NoGeometry {
        index: usize,
        name: String,
        path: std::path::PathBuf,
        bounds: String,
    },
}

/// A footprint rectangle on the floor: centre, half extents, yaw.
#[derive(Debug, Clone, Copy)]
struct Footprint {
    x: f64,
    y: f64,
    half: [f64; 2],
    yaw: f64,
}

impl Footprint {
    fn axes(&self) -> [[f64; 2]; 2] {
        let (s, c) = self.yaw.sin_cos();
        [[c, s], [-s, c]]
    }

    /// Half-length of the rectangle's shadow on a unit axis.
    fn extent_along(&self, axis: [f64; 2]) -> f64 {
        let [u, v] = self.axes();
        self.half[0] * (u[0] * axis[0] + u[1] * axis[1]).abs()
            + self.half[1] * (v[0] * axis[0] + v[1] * axis[1]).abs()
    }

    /// Separating-axis test with a clearance `gap`.
    fn overlaps(&self, other: &Footprint, gap: f64) -> bool {
        let d = [other.x - self.x, other.y - self.y];
        self.axes().into_iter().chain(other.axes()).all(|axis| {
            let distance = (d[0] * axis[0] + d[1] * axis[1]).abs();
            distance < self.extent_along(axis) + other.extent_along(axis) + gap
        })
    }
}

/// Poses (world from root link) that stand each object upright on tote 1's floor with a seeded yaw,
/// its footprint rectangle clear of the walls and of every other object. Larger footprints are placed first.
pub fn place_upright(
    models: &[&Model],
    rng: &mut ChaCha8Rng,
) -> Result<Vec<Isometry3<f64>>, PlacementError> {
    const TRIES: usize = 20_000;
    const GAP_M: f64 = 0.005;
    let hx = TOTE_OUTER_SIZE_M[0] / 2.0 - TOTE_WALL_M - GAP_M;
    let hy = TOTE_OUTER_SIZE_M[1] / 2.0 - TOTE_WALL_M - GAP_M;
    let bounds: Vec<Aabb> = models.iter().map(|m| model_aabb(m)).collect();
    for (index, b) in bounds.iter().enumerate() {
        let finite = b.min.iter().chain(b.max.iter()).all(|v| v.is_finite());
        if b.is_empty() || !finite {
            return Err(PlacementError::NoGeometry {
                index,
                name: models[index].name.clone(),
                path: models[index].source.clone(),
                bounds: if b.is_empty() {
                    "empty".into()
                } else {
                    format!(
                        "{:?} to {:?}",
                        b.min.coords.as_slice(),
                        b.max.coords.as_slice()
                    )
                },
            });
        }
    }
    let mut order: Vec<usize> = (0..models.len()).collect();
    order.sort_by(|&a, &b| {
        let area = |i: usize| bounds[i].size().x * bounds[i].size().y;
        area(b).total_cmp(&area(a)).then(a.cmp(&b))
    });
    let mut placed: Vec<Footprint> = Vec::new();
    let mut poses = vec![Isometry3::identity(); models.len()];
    for index in order {
        let b = bounds[index];
        let centre_xy = Vector3::new((b.min.x + b.max.x) / 2.0, (b.min.y + b.max.y) / 2.0, 0.0);
        let half = [b.size().x / 2.0, b.size().y / 2.0];
        let mut found = None;
        for _ in 0..TRIES {
            let yaw = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
            let probe = Footprint {
                x: 0.0,
                y: 0.0,
                half,
                yaw,
            };
            let (rx, ry) = (
                hx - probe.extent_along([1.0, 0.0]),
                hy - probe.extent_along([0.0, 1.0]),
            );
            if rx < 0.0 || ry < 0.0 {
                continue;
            }
            let candidate = Footprint {
                x: TOTE_1_CENTRE_M[0] + rng.random_range(-rx..=rx),
                y: TOTE_1_CENTRE_M[1] + rng.random_range(-ry..=ry),
                ..probe
            };
            if placed.iter().all(|p| !p.overlaps(&candidate, GAP_M)) {
                found = Some(candidate);
                break;
            }
        }
        let Some(f) = found else {
            return Err(PlacementError::NoRoom {
                index,
                name: models[index].name.clone(),
                tries: TRIES,
            });
        };
        placed.push(f);
        let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), f.yaw);
        // Put the footprint centre at (x, y) and the lowest point on the floor.
        let offset = rotation * centre_xy;
        poses[index] = Isometry3::from_parts(
            Translation3::new(f.x - offset.x, f.y - offset.y, TOTE_FLOOR_TOP_M - b.min.z),
            rotation,
        );
    }
    Ok(poses)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn footprints_overlap_only_when_they_touch() {
        let a = Footprint {
            x: 0.0,
            y: 0.0,
            half: [0.1, 0.02],
            yaw: 0.0,
        };
        let b = Footprint {
            x: 0.0,
            y: 0.05,
            half: [0.1, 0.02],
            yaw: 0.0,
        };
        assert!(!a.overlaps(&b, 0.005));
        assert!(a.overlaps(&b, 0.02));
        // Rotated a quarter turn, b's long side now reaches a.
        let c = Footprint {
            yaw: std::f64::consts::FRAC_PI_2,
            ..b
        };
        assert!(a.overlaps(&c, 0.0));
        // Diagonal neighbours whose axis-aligned boxes overlap but the rotated rectangles do not.
        let d = Footprint {
            x: 0.12,
            y: -0.12,
            half: [0.1, 0.01],
            yaw: std::f64::consts::FRAC_PI_4,
        };
        let e = Footprint {
            x: 0.0,
            y: 0.0,
            half: [0.1, 0.01],
            yaw: std::f64::consts::FRAC_PI_4,
        };
        assert!(!d.overlaps(&e, 0.0));
    }
}
