//! Procedural objects for domain randomisation: seeded boxes, cylinders, spheres and two-part
//! (T and L) shapes with random sizes and colours (and, where asked, boxes and cans too wide for
//! the jaw every way), written as homework-layout URDFs, so clutter labels can come from objects
//! that are neither the training nor the test objects.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::error::{SceneError, SceneResult};
use super::mesh_export::write_model_as_meshes;

/// Name prefix of generated objects (`Proc000`, `Proc001`, ...).
pub const PROCEDURAL_PREFIX: &str = "Proc";
/// Density of the generated objects (kg/m^3): between the shipped stand-ins' foam and filled cans.
pub const DENSITY_KG_M3: f64 = 400.0;
/// Masses are kept within the shipped objects' range (kg).
pub const MASS_RANGE_KG: (f64, f64) = (0.03, 0.5);
/// The narrowest side of an object too wide for the jaw (m): 3 mm over the 2F-85's 0.085 m stroke,
/// as the potted meat can's 0.088 m (its 0.084 m side is its height).
pub const UNFIT_MIN_SIDE_M: f64 = 0.088;

/// One primitive part: a box (sides), a cylinder (radius, length along z) or a sphere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Part {
    Box { size_m: [f64; 3] },
    Cylinder { radius_m: f64, length_m: f64 },
    Sphere { radius_m: f64 },
}

impl Part {
    fn volume_m3(&self) -> f64 {
        match *self {
            Self::Box { size_m: [a, b, c] } => a * b * c,
            Self::Cylinder { radius_m, length_m } => {
                std::f64::consts::PI * radius_m.powi(2) * length_m
            }
            Self::Sphere { radius_m } => 4.0 / 3.0 * std::f64::consts::PI * radius_m.powi(3),
        }
    }

    /// Half extents of the part's bounding box (m).
    fn half_extents_m(&self) -> [f64; 3] {
        match *self {
            Self::Box { size_m: [a, b, c] } => [a / 2.0, b / 2.0, c / 2.0],
            Self::Cylinder { radius_m, length_m } => [radius_m, radius_m, length_m / 2.0],
            Self::Sphere { radius_m } => [radius_m; 3],
        }
    }

    fn geometry_xml(&self) -> String {
        match *self {
            Self::Box { size_m: [a, b, c] } => format!(r#"<box size="{a:.4} {b:.4} {c:.4}"/>"#),
            Self::Cylinder { radius_m, length_m } => {
                format!(r#"<cylinder radius="{radius_m:.4}" length="{length_m:.4}"/>"#)
            }
            Self::Sphere { radius_m } => format!(r#"<sphere radius="{radius_m:.4}"/>"#),
        }
    }
}

/// A generated object: parts at offsets from the body frame, one colour, a mass.
#[derive(Debug, Clone, PartialEq)]
pub struct ProceduralObject {
    pub name: String,
    /// (part, offset of its centre in the body frame, m)
    pub parts: Vec<(Part, [f64; 3])>,
    pub rgba: [f64; 4],
    pub mass_kg: f64,
}

impl ProceduralObject {
    /// Drawn from `rng`: a box, cylinder or sphere, or a T or L of two boxes, each with at least one
    /// side the 0.085 m jaw can close across.
    pub fn random(name: String, rng: &mut ChaCha8Rng) -> Self {
        let mut r = |lo: f64, hi: f64| rng.random_range(lo..hi);
        let kind = (r(0.0, 5.0)) as u32;
        let parts = match kind {
            0 => vec![(
                Part::Box {
                    size_m: [r(0.025, 0.07), r(0.04, 0.2), r(0.02, 0.08)],
                },
                [0.0; 3],
            )],
            1 => vec![(
                Part::Cylinder {
                    radius_m: r(0.015, 0.035),
                    length_m: r(0.04, 0.18),
                },
                [0.0; 3],
            )],
            2 => vec![(
                Part::Sphere {
                    radius_m: r(0.02, 0.036),
                },
                [0.0; 3],
            )],
            _ => {
                // A handle and a cross piece at one end (T) or at a corner (L).
                let (w, len, h) = (r(0.02, 0.04), r(0.12, 0.25), r(0.02, 0.04));
                let (cross_len, cross_w) = (r(0.06, 0.13), r(0.025, 0.05));
                let x = if kind == 3 {
                    0.0
                } else {
                    cross_len / 2.0 - w / 2.0
                };
                vec![
                    (
                        Part::Box {
                            size_m: [w, len, h],
                        },
                        [0.0, 0.0, 0.0],
                    ),
                    (
                        Part::Box {
                            size_m: [cross_len, cross_w, h],
                        },
                        [x, len / 2.0 + cross_w / 2.0, 0.0],
                    ),
                ]
            }
        };
        Self::coloured(name, parts, rng)
    }

    /// Drawn from `rng`: a box or a can that no side of fits the jaw ([`UNFIT_MIN_SIDE_M`] and
    /// up, as the homework's master chef and potted meat cans), so that a network trained in bins
    /// holding them sees what it cannot lift.
    pub fn random_unfit(name: String, rng: &mut ChaCha8Rng) -> Self {
        let mut r = |lo: f64, hi: f64| rng.random_range(lo..hi);
        let side = (UNFIT_MIN_SIDE_M, 0.13);
        let part = match r(0.0, 2.0) < 1.0 {
            true => Part::Box {
                size_m: [r(side.0, side.1), r(side.0, side.1), r(side.0, side.1)],
            },
            false => Part::Cylinder {
                radius_m: r(side.0 / 2.0, side.1 / 2.0),
                length_m: r(side.0, 0.15),
            },
        };
        Self::coloured(name, vec![(part, [0.0; 3])], rng)
    }

    /// `parts` with a random colour and the mass of their volume at [`DENSITY_KG_M3`], clamped.
    fn coloured(name: String, parts: Vec<(Part, [f64; 3])>, rng: &mut ChaCha8Rng) -> Self {
        let mut r = |lo: f64, hi: f64| rng.random_range(lo..hi);
        let rgba = [r(0.05, 0.95), r(0.05, 0.95), r(0.05, 0.95), 1.0];
        let volume: f64 = parts.iter().map(|(p, _)| p.volume_m3()).sum();
        let mass_kg = (DENSITY_KG_M3 * volume).clamp(MASS_RANGE_KG.0, MASS_RANGE_KG.1);
        Self {
            name,
            parts,
            rgba,
            mass_kg,
        }
    }

    /// Bounding box of all parts in the body frame: (min, max) corners (m).
    pub fn bounds_m(&self) -> ([f64; 3], [f64; 3]) {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for (part, at) in &self.parts {
            let h = part.half_extents_m();
            for k in 0..3 {
                lo[k] = lo[k].min(at[k] - h[k]);
                hi[k] = hi[k].max(at[k] + h[k]);
            }
        }
        (lo, hi)
    }

    /// The URDF text: one link, a visual and a collision per part, the inertia of the solid
    /// bounding box of the given mass about its centre (the centre of mass is put there too).
    pub fn urdf(&self) -> String {
        let (lo, hi) = self.bounds_m();
        let c: Vec<f64> = (0..3).map(|k| (lo[k] + hi[k]) / 2.0).collect();
        let d: Vec<f64> = (0..3).map(|k| hi[k] - lo[k]).collect();
        let m = self.mass_kg;
        let (ixx, iyy, izz) = (
            m * (d[1] * d[1] + d[2] * d[2]) / 12.0,
            m * (d[0] * d[0] + d[2] * d[2]) / 12.0,
            m * (d[0] * d[0] + d[1] * d[1]) / 12.0,
        );
        let [cr, cg, cb, ca] = self.rgba;
        let mut s = format!(
            r#"<?xml version="1.0"?>
<!-- {name}: procedural object written by `pickmap make-objects`. Bounding box {dx:.3}x{dy:.3}x{dz:.3} m, mass {m:.3} kg. -->
<robot name="{name}">
  <link name="base_link">
    <contact>
      <lateral_friction value="0.8"/>
      <restitution value="0"/>
    </contact>
    <inertial>
      <origin xyz="{c0:.4} {c1:.4} {c2:.4}" rpy="0 0 0"/>
      <mass value="{m:.4}"/>
      <inertia ixx="{ixx:.6e}" ixy="0" ixz="0" iyy="{iyy:.6e}" iyz="0" izz="{izz:.6e}"/>
    </inertial>
"#,
            name = self.name,
            dx = d[0],
            dy = d[1],
            dz = d[2],
            c0 = c[0],
            c1 = c[1],
            c2 = c[2],
        );
        for (i, (part, at)) in self.parts.iter().enumerate() {
            let origin = format!(
                r#"<origin xyz="{:.4} {:.4} {:.4}" rpy="0 0 0"/>"#,
                at[0], at[1], at[2]
            );
            let geometry = part.geometry_xml();
            let _ = write!(
                s,
                r#"    <visual name="part{i}">
      {origin}
      <geometry>{geometry}</geometry>
      <material name="colour"><color rgba="{cr:.3} {cg:.3} {cb:.3} {ca}"/></material>
    </visual>
    <collision name="part{i}">
      {origin}
      <geometry>{geometry}</geometry>
    </collision>
"#
            );
        }
        s += "  </link>\n</robot>\n";
        s
    }
}

/// `count` objects from `seed`, named `Proc000`, `Proc001`, ...
pub fn procedural_objects(count: usize, seed: u64) -> Vec<ProceduralObject> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|i| ProceduralObject::random(format!("{PROCEDURAL_PREFIX}{i:03}"), &mut rng))
        .collect()
}

/// `count` objects too wide for the jaw from `seed` (a stream of their own, so the fitting objects
/// of the same seed stay as they are), named on from `Proc{first_index:03}`.
pub fn unfit_objects(count: usize, first_index: usize, seed: u64) -> Vec<ProceduralObject> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(1);
    (first_index..first_index + count)
        .map(|i| ProceduralObject::random_unfit(format!("{PROCEDURAL_PREFIX}{i:03}"), &mut rng))
        .collect()
}

/// How many procedural objects of each kind a set gets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ProceduralCounts {
    /// Objects with a side the jaw closes across.
    pub fitting: usize,
    /// Objects too wide for the jaw every way ([`unfit_objects`]), named after the fitting ones.
    pub unfit: usize,
}

/// Most procedural objects one set may hold: far more than a bin or a training run uses, and each
/// object is generated in memory before anything is written.
pub const MAX_PROCEDURAL_OBJECTS: usize = 10_000;

/// One line on what [`write_object_set`] wrote (`names`: its procedural objects).
pub fn summary(shipped: &super::ObjectSet, names: &[String], meshes: bool, out: &Path) -> String {
    format!(
        "wrote {} shipped and {} procedural objects ({} .. {}){} to {}",
        shipped.names.len(),
        names.len(),
        names.first().map_or("-", String::as_str),
        names.last().map_or("-", String::as_str),
        if meshes { " as meshes" } else { "" },
        out.display()
    )
}

/// Writes a homework-layout object set at `out`: a copy of every object of `shipped` (and its
/// `split.csv`), plus `counts` procedural objects from `seed`, listed as training objects. With
/// `meshes`, every object is written as meshes instead (see [`write_model_as_meshes`]), as the
/// homework's YCB files are. Refuses an `out` that already holds objects, and a `count` above
/// [`MAX_PROCEDURAL_OBJECTS`], before writing anything. Returns the procedural names.
pub fn write_object_set(
    shipped: &super::ObjectSet,
    out: &Path,
    counts: ProceduralCounts,
    seed: u64,
    meshes: bool,
) -> SceneResult<Vec<String>> {
    let count = counts.fitting + counts.unfit;
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| SceneError::Io { path, source }
    };
    if count > MAX_PROCEDURAL_OBJECTS {
        return Err(SceneError::ObjectSet {
            dir: out.to_path_buf(),
            message: format!(
                "{count} procedural objects asked for; at most {MAX_PROCEDURAL_OBJECTS}"
            ),
        });
    }
    if out.is_dir() && super::ObjectSet::open(out).is_ok() {
        return Err(SceneError::ObjectSet {
            dir: out.to_path_buf(),
            message: "already holds objects; make-objects writes a fresh set".into(),
        });
    }
    let mut split = String::from("name,split\n");
    for name in &shipped.names {
        let dir = out.join(name);
        if meshes {
            write_model_as_meshes(&shipped.load(name)?, &dir)?;
        } else {
            std::fs::create_dir_all(&dir).map_err(io(&dir))?;
            let from = shipped.urdf_path(name);
            std::fs::copy(&from, dir.join("model.urdf")).map_err(io(&from))?;
        }
        let kind = match shipped.split.iter().find(|(n, _)| n == name) {
            Some((_, super::object_set::Split::Test)) => "test",
            Some((_, super::object_set::Split::Train)) => "train",
            None => continue,
        };
        let _ = writeln!(split, "{name},{kind}");
    }
    let mut objects = procedural_objects(counts.fitting, seed);
    objects.extend(unfit_objects(counts.unfit, counts.fitting, seed));
    for o in &objects {
        let dir: PathBuf = out.join(&o.name);
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        let path = dir.join("model.urdf");
        std::fs::write(&path, o.urdf()).map_err(io(&path))?;
        if meshes {
            write_model_as_meshes(&super::urdf::load_urdf(&path)?, &dir)?;
        }
        let _ = writeln!(split, "{},train", o.name);
    }
    let split_path = out.join("split.csv");
    std::fs::write(&split_path, split).map_err(io(&split_path))?;
    Ok(objects.into_iter().map(|o| o.name).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn objects_are_seeded_graspable_and_load_as_urdf() {
        let a = procedural_objects(40, 7);
        assert_eq!(a, procedural_objects(40, 7), "same seed, same objects");
        assert_ne!(a, procedural_objects(40, 8));
        let dir = tempfile::tempdir().unwrap();
        let mut kinds = std::collections::BTreeSet::new();
        for o in &a {
            let (lo, hi) = o.bounds_m();
            let mut d: Vec<f64> = (0..3).map(|k| hi[k] - lo[k]).collect();
            d.sort_by(f64::total_cmp);
            // Some side fits the 0.085 m jaw, and nothing is bigger than the tote's 0.2 m depth
            // allows to sit low.
            assert!(d[0] <= 0.075 && d[2] <= 0.3, "{}: {d:?}", o.name);
            assert!((MASS_RANGE_KG.0..=MASS_RANGE_KG.1).contains(&o.mass_kg));
            kinds.insert(
                format!("{:?}", std::mem::discriminant(&o.parts[0].0)) + &o.parts.len().to_string(),
            );
            let path = dir.path().join(format!("{}.urdf", o.name));
            std::fs::write(&path, o.urdf()).unwrap();
            let model = crate::scene::urdf::load_urdf(&path).unwrap();
            assert_eq!(model.name, o.name);
        }
        assert!(
            kinds.len() >= 4,
            "boxes, cylinders, spheres and two-part shapes: {kinds:?}"
        );
    }

    fn fitting(count: usize) -> ProceduralCounts {
        ProceduralCounts {
            fitting: count,
            unfit: 0,
        }
    }

    #[test]
    fn unfit_objects_are_too_wide_for_the_jaw_every_way_and_leave_the_fitting_ones_alone() {
        let unfit = unfit_objects(30, 40, 7);
        assert_eq!(unfit, unfit_objects(30, 40, 7), "same seed, same objects");
        assert_eq!(unfit[0].name, "Proc040");
        assert_ne!(
            unfit[0],
            procedural_objects(41, 7)[40],
            "a stream of their own"
        );
        let mut shapes = std::collections::BTreeSet::new();
        for o in &unfit {
            let (lo, hi) = o.bounds_m();
            let narrowest = (0..3).map(|k| hi[k] - lo[k]).fold(f64::INFINITY, f64::min);
            // The jaw opens 0.085 m: no side of these fits it.
            assert!(narrowest > 0.085, "{}: {narrowest}", o.name);
            assert!((MASS_RANGE_KG.0..=MASS_RANGE_KG.1).contains(&o.mass_kg));
            shapes.insert(format!("{:?}", std::mem::discriminant(&o.parts[0].0)));
        }
        assert_eq!(shapes.len(), 2, "boxes and cans");
    }

    #[test]
    fn too_many_objects_is_an_error_before_anything_is_written() {
        let shipped = crate::scene::ObjectSet::open(&crate::scene::ObjectSet::shipped_dir(
            &crate::scene::object_set::built_in_assets_dir(),
        ))
        .unwrap();
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("set");
        let err = write_object_set(
            &shipped,
            &out,
            fitting(MAX_PROCEDURAL_OBJECTS + 1),
            1,
            false,
        )
        .unwrap_err();
        assert!(
            err.to_string().contains("10001 procedural objects"),
            "{err}"
        );
        assert!(!out.exists(), "nothing written");
    }

    #[test]
    fn object_set_copies_the_shipped_objects_and_lists_the_new_ones_as_training() {
        let shipped = crate::scene::ObjectSet::open(&crate::scene::ObjectSet::shipped_dir(
            &crate::scene::object_set::built_in_assets_dir(),
        ))
        .unwrap();
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("set");
        let counts = ProceduralCounts {
            fitting: 3,
            unfit: 1,
        };
        let names = write_object_set(&shipped, &out, counts, 1, false).unwrap();
        assert_eq!(names, ["Proc000", "Proc001", "Proc002", "Proc003"]);
        let set = crate::scene::ObjectSet::open(&out).unwrap();
        assert_eq!(set.names.len(), shipped.names.len() + 4);
        let train = set
            .names_in(crate::scene::object_set::Split::Train)
            .unwrap();
        assert!(train.iter().any(|n| n == "YcbHammer") && train.iter().any(|n| n == "Proc002"));
        assert_eq!(
            set.names_in(crate::scene::object_set::Split::Test).unwrap(),
            shipped
                .names_in(crate::scene::object_set::Split::Test)
                .unwrap()
        );
        assert!(set.load("Proc001").is_ok());
        assert!(
            write_object_set(&shipped, &out, fitting(3), 1, false).is_err(),
            "an existing set is never written over"
        );
    }
}
