//! An object written as meshes in the layout of the homework's YCB files: a visual OBJ with its
//! colours, a collision OBJ with one convex part per collision shape, and a URDF named `model.urdf`.

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::Isometry3;

use super::description::{MeshPart, Model};
use super::error::{SceneError, SceneResult};
use super::urdf::render_parts;

/// File names inside an object's folder, as the homework's objects have them.
pub const VISUAL_OBJ: &str = "textured.obj";
pub const VISUAL_MTL: &str = "textured.mtl";
pub const COLLISION_OBJ: &str = "collision.obj";

/// One OBJ being written: vertices are numbered across the whole file.
#[derive(Default)]
struct ObjWriter {
    text: String,
    vertices: usize,
}

impl ObjWriter {
    /// Appends `part` as object `name` (with material `material`, if any), posed by `pose`.
    fn part(&mut self, name: &str, material: Option<&str>, part: &MeshPart, pose: &Isometry3<f64>) {
        let mesh = &part.mesh;
        let _ = writeln!(self.text, "o {name}");
        if let Some(m) = material {
            let _ = writeln!(self.text, "usemtl {m}");
        }
        for p in &mesh.positions {
            let w = pose * nalgebra::Point3::new(p[0] as f64, p[1] as f64, p[2] as f64);
            let _ = writeln!(self.text, "v {:.6} {:.6} {:.6}", w.x, w.y, w.z);
        }
        let with_normals = mesh.normals.len() == mesh.positions.len();
        if with_normals {
            for n in &mesh.normals {
                let w =
                    pose.rotation * nalgebra::Vector3::new(n[0] as f64, n[1] as f64, n[2] as f64);
                let _ = writeln!(self.text, "vn {:.6} {:.6} {:.6}", w.x, w.y, w.z);
            }
        }
        for t in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| self.vertices + i as usize + 1);
            let _ = if with_normals {
                writeln!(self.text, "f {a}//{a} {b}//{b} {c}//{c}")
            } else {
                writeln!(self.text, "f {a} {b} {c}")
            };
        }
        self.vertices += mesh.positions.len();
    }
}

/// Writes `model`'s root link into `dir` as meshes: `textured.obj` (+ `.mtl`) from its visuals,
/// `collision.obj` with one part per collision shape (each becomes one convex hull when loaded),
/// and `model.urdf` with the link's mass, inertia and contact parameters. Textures are not
/// carried over (the shipped objects have none); colours are.
pub fn write_model_as_meshes(model: &Model, dir: &Path) -> SceneResult<()> {
    let link = &model.links[model.root];
    let mut visual = ObjWriter {
        text: format!(
            "# {} exported by pickmap\nmtllib {VISUAL_MTL}\n",
            model.name
        ),
        ..Default::default()
    };
    let mut mtl = String::new();
    let mut k = 0;
    for v in &link.visuals {
        for part in &v.render_parts {
            let name = format!("visual_{k}");
            let [r, g, b, a] = part
                .material
                .as_ref()
                .map_or([0.8, 0.8, 0.8, 1.0], |m| m.rgba);
            let _ = writeln!(mtl, "newmtl {name}\nKd {r:.4} {g:.4} {b:.4}\nd {a:.4}\n");
            visual.part(&name, Some(&name), part, &v.link_from_visual);
            k += 1;
        }
    }
    let mut collision = ObjWriter {
        text: format!("# {} collision parts exported by pickmap\n", model.name),
        ..Default::default()
    };
    let mut k = 0;
    for c in &link.collisions {
        for part in render_parts(&c.shape, None) {
            collision.part(&format!("part_{k}"), None, &part, &c.link_from_collision);
            k += 1;
        }
    }
    if k == 0 {
        return Err(SceneError::ObjectSet {
            dir: dir.to_path_buf(),
            message: format!("'{}' has no collision shapes to export", model.name),
        });
    }
    let mut inertial = String::new();
    if let Some(i) = &link.inertial {
        let t = i.link_from_com.translation.vector;
        let (roll, pitch, yaw) = i.link_from_com.rotation.euler_angles();
        let [ixx, iyy, izz, ixy, ixz, iyz] = i.inertia;
        let _ = write!(
            inertial,
            "    <inertial>\n      <origin xyz=\"{} {} {}\" rpy=\"{roll} {pitch} {yaw}\"/>\n      <mass value=\"{}\"/>\n      <inertia ixx=\"{ixx}\" ixy=\"{ixy}\" ixz=\"{ixz}\" iyy=\"{iyy}\" iyz=\"{iyz}\" izz=\"{izz}\"/>\n    </inertial>\n",
            t.x, t.y, t.z, i.mass_kg
        );
    }
    let mut contact = String::from("    <contact>\n");
    if let Some(f) = link.contact.lateral_friction {
        let _ = writeln!(contact, "      <lateral_friction value=\"{f}\"/>");
    }
    if let Some(r) = link.contact.restitution {
        let _ = writeln!(contact, "      <restitution value=\"{r}\"/>");
    }
    contact += "    </contact>\n";
    // The homework's files name every robot "model.urdf"; the object's name is its folder's.
    let urdf = format!(
        "<?xml version=\"1.0\"?>\n<!-- {name} as meshes, written by the make-objects command of pickmap. -->\n<robot name=\"model.urdf\">\n  <link name=\"base_link\">\n{contact}{inertial}    <visual>\n      <geometry><mesh filename=\"{VISUAL_OBJ}\" scale=\"1 1 1\"/></geometry>\n    </visual>\n    <collision>\n      <geometry><mesh filename=\"{COLLISION_OBJ}\" scale=\"1 1 1\"/></geometry>\n    </collision>\n  </link>\n</robot>\n",
        name = model.name
    );
    std::fs::create_dir_all(dir).map_err(|source| SceneError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    for (file, text) in [
        (VISUAL_OBJ, &visual.text),
        (VISUAL_MTL, &mtl),
        (COLLISION_OBJ, &collision.text),
        ("model.urdf", &urdf),
    ] {
        let path = dir.join(file);
        std::fs::write(&path, text).map_err(|source| SceneError::Io { path, source })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::description::Shape;

    #[test]
    fn a_shipped_object_comes_back_with_the_same_mass_friction_bounds_and_part_count() {
        let assets = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/objects");
        let set = crate::scene::ObjectSet::open(&assets).unwrap();
        let original = set.load("YcbHammer").unwrap();
        let dir = tempfile::tempdir().unwrap();
        write_model_as_meshes(&original, &dir.path().join("YcbHammer")).unwrap();
        let exported = crate::scene::ObjectSet::open(dir.path())
            .unwrap()
            .load("YcbHammer")
            .unwrap();
        assert_eq!(exported.name, "YcbHammer", "named by its folder");
        assert_eq!(exported.mass_kg(), original.mass_kg());
        let (a, b) = (
            &original.links[original.root],
            &exported.links[exported.root],
        );
        assert_eq!(a.contact, b.contact);
        assert_eq!(a.inertial.unwrap().inertia, b.inertial.unwrap().inertia);
        // Two boxes (handle, head) become two convex parts of one collision mesh.
        let Shape::Mesh { parts, .. } = &b.collisions[0].shape else {
            panic!("collision is a mesh");
        };
        assert_eq!(parts.len(), a.collisions.len());
        // The hammer's bounding box is 0.13 x 0.33 x 0.034 m in its URDF comment.
        let mut bounds = crate::scene::mesh::Aabb::empty();
        for c in &b.collisions {
            bounds.merge(&c.shape.aabb_at(&c.link_from_collision));
        }
        let size = bounds.size();
        for (got, want) in [size.x, size.y, size.z].iter().zip([0.13, 0.33, 0.034]) {
            assert!((got - want).abs() < 1e-4, "{size:?}");
        }
    }
}
