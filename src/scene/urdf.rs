//! URDF loading (urdf-rs for the structure, roxmltree for checks and PyBullet's `<contact>` extension).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use super::description::*;
use super::error::{BadNumber, SceneError, SceneResult};
use super::mesh::TriMesh;
use super::mesh_file::load_mesh_file;
use super::texture::Texture;

const KNOWN_GEOMETRY: [&str; 5] = ["box", "cylinder", "sphere", "capsule", "mesh"];
const CIRCLE_SEGMENTS: u32 = 24;
const SPHERE_RINGS: u32 = 12;

/// Loads a URDF file with its meshes and textures.
pub fn load_urdf(path: &Path) -> SceneResult<Model> {
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    load_urdf_str(&text, path)
}

/// Loads URDF text; `path` locates relative mesh and texture paths and names the file in errors.
pub fn load_urdf_str(text: &str, path: &Path) -> SceneResult<Model> {
    let contacts = scan_xml(text, path)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| SceneError::MalformedUrdf {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let base_dir = path
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."));
    let named_materials: HashMap<&str, &urdf_rs::Material> = robot
        .materials
        .iter()
        .map(|m| (m.name.as_str(), m))
        .collect();
    let mut mesh_cache: HashMap<(PathBuf, [u32; 3]), Vec<MeshPart>> = HashMap::new();

    let mut links = Vec::with_capacity(robot.links.len());
    for link in &robot.links {
        let mut visuals = Vec::with_capacity(link.visual.len());
        for visual in &link.visual {
            let shape = load_shape(
                &visual.geometry,
                path,
                &base_dir,
                &link.name,
                &mut mesh_cache,
            )?;
            let material = match &visual.material {
                Some(m) => Some(resolve_material(
                    m,
                    &named_materials,
                    path,
                    &base_dir,
                    &link.name,
                )?),
                None => None,
            };
            let render_parts = render_parts(&shape, material.as_ref());
            visuals.push(Visual {
                link_from_visual: pose(&visual.origin),
                shape,
                material,
                render_parts,
            });
        }
        let mut collisions = Vec::with_capacity(link.collision.len());
        for collision in &link.collision {
            let shape = load_shape(
                &collision.geometry,
                path,
                &base_dir,
                &link.name,
                &mut mesh_cache,
            )?;
            collisions.push(Collision {
                link_from_collision: pose(&collision.origin),
                shape,
            });
        }
        let i = &link.inertial;
        let inertial = (i.mass.value > 0.0).then(|| Inertial {
            link_from_com: pose(&i.origin),
            mass_kg: i.mass.value,
            inertia: [
                i.inertia.ixx,
                i.inertia.iyy,
                i.inertia.izz,
                i.inertia.ixy,
                i.inertia.ixz,
                i.inertia.iyz,
            ],
        });
        let contact = contacts.get(&link.name).copied().unwrap_or(ContactParams {
            lateral_friction: None,
            restitution: None,
        });
        links.push(Link {
            name: link.name.clone(),
            visuals,
            collisions,
            inertial,
            contact,
        });
    }

    let index_of = |name: &str, role: &str, joint: &str| {
        links
            .iter()
            .position(|l| l.name == name)
            .ok_or_else(|| SceneError::BadStructure {
                path: path.to_path_buf(),
                message: format!(
                    "joint '{joint}' names {role} link '{name}', which does not exist"
                ),
            })
    };
    let mut joints = Vec::with_capacity(robot.joints.len());
    for j in &robot.joints {
        let kind = match j.joint_type {
            urdf_rs::JointType::Fixed => JointKind::Fixed,
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Continuous => JointKind::Continuous,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            ref other => {
                return Err(SceneError::BadStructure {
                    path: path.to_path_buf(),
                    message: format!("joint '{}' has unsupported type {other:?}", j.name),
                });
            }
        };
        let axis_raw = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
        let axis = Unit::try_new(axis_raw, 1e-12).ok_or_else(|| SceneError::BadStructure {
            path: path.to_path_buf(),
            message: format!("joint '{}' has a zero axis", j.name),
        })?;
        let limits =
            matches!(kind, JointKind::Revolute | JointKind::Prismatic).then(|| JointLimits {
                lower: j.limit.lower,
                upper: j.limit.upper,
                effort: j.limit.effort,
                velocity: j.limit.velocity,
            });
        let mimic = j.mimic.as_ref().map(|m| Mimic {
            joint: m.joint.clone(),
            multiplier: m.multiplier.unwrap_or(1.0),
            offset: m.offset.unwrap_or(0.0),
        });
        joints.push(Joint {
            name: j.name.clone(),
            kind,
            parent: index_of(&j.parent.link, "parent", &j.name)?,
            child: index_of(&j.child.link, "child", &j.name)?,
            parent_from_joint: pose(&j.origin),
            axis,
            limits,
            mimic,
        });
    }
    for j in &joints {
        if let Some(m) = &j.mimic
            && !joints.iter().any(|o| o.name == m.joint)
        {
            return Err(SceneError::BadStructure {
                path: path.to_path_buf(),
                message: format!(
                    "joint '{}' mimics '{}', which does not exist",
                    j.name, m.joint
                ),
            });
        }
    }
    let roots: Vec<usize> = (0..links.len())
        .filter(|&i| !joints.iter().any(|j| j.child == i))
        .collect();
    if roots.len() != 1 {
        return Err(SceneError::BadStructure {
            path: path.to_path_buf(),
            message: format!("expected one root link, found {}", roots.len()),
        });
    }
    Ok(Model {
        name: robot.name.clone(),
        source: path.to_path_buf(),
        links,
        joints,
        root: roots[0],
    })
}

/// Deepest element nesting accepted in a URDF.
const MAX_XML_DEPTH: usize = 256;

/// Deepest element nesting of a parsed document. roxmltree parses any depth without recursing;
/// urdf-rs recurses per level, so its input is bounded by this first.
fn nesting_depth(doc: &roxmltree::Document) -> usize {
    // Nodes come in document order, a parent before its children; ids index them.
    let mut depth = vec![0usize; doc.descendants().count()];
    let mut deepest = 0;
    for node in doc.descendants().filter(|n| n.is_element()) {
        let d = node.parent().map_or(0, |p| depth[p.id().get() as usize]) + 1;
        depth[node.id().get() as usize] = d;
        deepest = deepest.max(d);
    }
    deepest
}

/// What a numeric attribute must hold: how many numbers (None: any count) and a test on each.
struct NumberRule {
    count: Option<usize>,
    valid: fn(f64) -> bool,
    expected: &'static str,
}

fn finite(v: f64) -> bool {
    v.is_finite()
}
fn positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}
fn non_negative(v: f64) -> bool {
    v.is_finite() && v >= 0.0
}
fn unit_interval(v: f64) -> bool {
    v.is_finite() && (0.0..=1.0).contains(&v)
}
fn non_zero(v: f64) -> bool {
    v.is_finite() && v != 0.0
}

/// The rule for attribute `attribute` of element `tag`, if it is a number this loader uses.
fn number_rule(tag: &str, attribute: &str) -> Option<NumberRule> {
    let rule = |count, valid, expected| {
        Some(NumberRule {
            count,
            valid,
            expected,
        })
    };
    match (tag, attribute) {
        ("origin", "xyz" | "rpy") | ("axis", "xyz") => {
            rule(Some(3), finite, "three finite numbers")
        }
        ("mass", "value") => rule(Some(1), positive, "a mass above 0 kg"),
        ("inertia", "ixx" | "iyy" | "izz") => rule(
            Some(1),
            non_negative,
            "a finite moment of inertia at least 0",
        ),
        ("inertia", "ixy" | "ixz" | "iyz") => rule(Some(1), finite, "a finite product of inertia"),
        ("box", "size") => rule(Some(3), positive, "three sizes above 0 m"),
        ("cylinder" | "capsule", "radius" | "length") | ("sphere", "radius") => {
            rule(Some(1), positive, "a length above 0 m")
        }
        ("mesh", "scale") => rule(Some(3), non_zero, "three finite, non-zero scale factors"),
        ("limit", "lower" | "upper") => rule(Some(1), finite, "a finite limit"),
        ("limit", "effort" | "velocity") => {
            rule(Some(1), non_negative, "a finite limit at least 0")
        }
        ("color", "rgba") => rule(Some(4), unit_interval, "four numbers from 0 to 1"),
        ("lateral_friction" | "rolling_friction" | "spinning_friction", "value") => rule(
            Some(1),
            non_negative,
            "a finite friction coefficient at least 0",
        ),
        ("restitution", "value") => rule(Some(1), unit_interval, "a restitution from 0 to 1"),
        _ => None,
    }
}

/// Every number the loader uses must parse, be finite and lie in its range; the error names the
/// file, the link (or joint or material) and the element.
fn check_numbers(root: roxmltree::Node, path: &Path) -> SceneResult<()> {
    for node in root.descendants().filter(|n| n.is_element()) {
        let tag = node.tag_name().name();
        for attribute in node.attributes() {
            let Some(rule) = number_rule(tag, attribute.name()) else {
                continue;
            };
            let raw = attribute.value();
            let numbers: Vec<Option<f64>> = raw
                .split_whitespace()
                .map(|t| t.parse::<f64>().ok())
                .collect();
            let count_ok = rule.count.is_none_or(|c| c == numbers.len());
            let values_ok = numbers.iter().all(|n| n.is_some_and(rule.valid));
            if count_ok && values_ok && !numbers.is_empty() {
                continue;
            }
            let owner = node
                .ancestors()
                .find(|a| a.is_element() && ["link", "joint"].contains(&a.tag_name().name()))
                .map(|a| {
                    format!(
                        "{} '{}'",
                        a.tag_name().name(),
                        a.attribute("name").unwrap_or("")
                    )
                })
                .unwrap_or_else(|| "robot".into());
            let mut element: Vec<&str> = node
                .ancestors()
                .take_while(|a| {
                    a.is_element() && !["link", "joint", "robot"].contains(&a.tag_name().name())
                })
                .map(|a| a.tag_name().name())
                .collect();
            element.reverse();
            return Err(SceneError::BadNumber {
                path: path.to_path_buf(),
                number: Box::new(BadNumber {
                    owner,
                    element: element.join("/"),
                    attribute: attribute.name().to_string(),
                    value: raw.to_string(),
                    expected: rule.expected.to_string(),
                }),
            });
        }
    }
    Ok(())
}

/// Checks the XML, the geometry elements and every number, and reads each link's `<contact>` parameters.
fn scan_xml(text: &str, path: &Path) -> SceneResult<HashMap<String, ContactParams>> {
    let doc = roxmltree::Document::parse(text).map_err(|e| SceneError::MalformedUrdf {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    // urdf-rs reads the same text next and would overflow the stack on a file nested thousands deep.
    let depth = nesting_depth(&doc);
    if depth > MAX_XML_DEPTH {
        return Err(SceneError::MalformedUrdf {
            path: path.to_path_buf(),
            message: format!(
                "elements nest {depth} levels deep (at most {MAX_XML_DEPTH}; a URDF needs about 6)"
            ),
        });
    }
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(SceneError::MalformedUrdf {
            path: path.to_path_buf(),
            message: format!(
                "root element is <{}>, expected <robot>",
                root.tag_name().name()
            ),
        });
    }
    check_numbers(root, path)?;
    let mut contacts = HashMap::new();
    for link in root.children().filter(|n| n.has_tag_name("link")) {
        let name = link.attribute("name").unwrap_or("").to_string();
        for element in link
            .children()
            .filter(|n| n.has_tag_name("visual") || n.has_tag_name("collision"))
        {
            let Some(geometry) = element.children().find(|n| n.has_tag_name("geometry")) else {
                return Err(SceneError::MalformedUrdf {
                    path: path.to_path_buf(),
                    message: format!(
                        "link '{name}': <{}> without <geometry>",
                        element.tag_name().name()
                    ),
                });
            };
            match geometry.children().find(|n| n.is_element()) {
                Some(shape) if KNOWN_GEOMETRY.contains(&shape.tag_name().name()) => {}
                Some(shape) => {
                    return Err(SceneError::UnknownGeometry {
                        path: path.to_path_buf(),
                        link: name,
                        element: shape.tag_name().name().to_string(),
                    });
                }
                None => {
                    return Err(SceneError::MalformedUrdf {
                        path: path.to_path_buf(),
                        message: format!("link '{name}': empty <geometry>"),
                    });
                }
            }
        }
        if let Some(contact) = link.children().find(|n| n.has_tag_name("contact")) {
            let value = |tag: &str| -> SceneResult<Option<f64>> {
                let Some(node) = contact.children().find(|n| n.has_tag_name(tag)) else {
                    return Ok(None);
                };
                let raw = node.attribute("value").unwrap_or("");
                raw.trim()
                    .parse::<f64>()
                    .map(Some)
                    .map_err(|_| SceneError::MalformedUrdf {
                        path: path.to_path_buf(),
                        message: format!("link '{name}': <{tag} value=\"{raw}\"> is not a number"),
                    })
            };
            let params = ContactParams {
                lateral_friction: value("lateral_friction")?,
                restitution: value("restitution")?,
            };
            contacts.insert(name, params);
        }
    }
    Ok(contacts)
}

fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
        UnitQuaternion::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]),
    )
}

/// Resolves `package://pkg/rest`, `file://abs` and relative paths against the URDF's folder.
pub fn resolve_path(filename: &str, base_dir: &Path) -> PathBuf {
    if let Some(rest) = filename.strip_prefix("package://") {
        let (package, inner) = rest.split_once('/').unwrap_or((rest, ""));
        for ancestor in base_dir.ancestors() {
            if ancestor.file_name().and_then(|n| n.to_str()) == Some(package) {
                return ancestor.join(inner);
            }
            let candidate = ancestor.join(package).join(inner);
            if candidate.exists() {
                return candidate;
            }
        }
        return base_dir.join(inner);
    }
    let plain = filename.strip_prefix("file://").unwrap_or(filename);
    let p = Path::new(plain);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        base_dir.join(p)
    }
}

fn load_shape(
    geometry: &urdf_rs::Geometry,
    urdf: &Path,
    base_dir: &Path,
    link: &str,
    cache: &mut HashMap<(PathBuf, [u32; 3]), Vec<MeshPart>>,
) -> SceneResult<Shape> {
    Ok(match geometry {
        urdf_rs::Geometry::Box { size } => Shape::Box {
            size_m: Vector3::new(size[0], size[1], size[2]),
        },
        urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
            radius_m: *radius,
            length_m: *length,
        },
        urdf_rs::Geometry::Sphere { radius } => Shape::Sphere { radius_m: *radius },
        urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule {
            radius_m: *radius,
            length_m: *length,
        },
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let mesh_path = resolve_path(filename, base_dir);
            if mesh_path.exists() && !mesh_path.is_file() {
                return Err(SceneError::BadMesh {
                    path: mesh_path,
                    message: format!(
                        "named by link '{link}' of {}, is not a regular file",
                        urdf.display()
                    ),
                });
            }
            if !mesh_path.is_file() {
                return Err(SceneError::MissingMesh {
                    urdf: urdf.to_path_buf(),
                    link: link.to_string(),
                    mesh: mesh_path,
                });
            }
            let s = scale.map(|s| [s[0], s[1], s[2]]).unwrap_or([1.0; 3]);
            let s32 = [s[0] as f32, s[1] as f32, s[2] as f32];
            let key = (mesh_path.clone(), s32.map(f32::to_bits));
            let parts = match cache.get(&key) {
                Some(parts) => parts.clone(),
                None => {
                    let parts = load_mesh_file(&mesh_path, s32)?;
                    cache.insert(key, parts.clone());
                    parts
                }
            };
            Shape::Mesh {
                path: mesh_path,
                scale: Vector3::new(s[0], s[1], s[2]),
                parts,
            }
        }
    })
}

fn resolve_material(
    m: &urdf_rs::Material,
    named: &HashMap<&str, &urdf_rs::Material>,
    urdf: &Path,
    base_dir: &Path,
    link: &str,
) -> SceneResult<Material> {
    let global = named.get(m.name.as_str());
    let color = m.color.as_ref().or(global.and_then(|g| g.color.as_ref()));
    let texture = m
        .texture
        .as_ref()
        .or(global.and_then(|g| g.texture.as_ref()));
    let rgba = color
        .map(|c| {
            [
                c.rgba[0] as f32,
                c.rgba[1] as f32,
                c.rgba[2] as f32,
                c.rgba[3] as f32,
            ]
        })
        .unwrap_or([1.0; 4]);
    let texture = match texture {
        Some(t) if !t.filename.is_empty() => {
            let texture_path = resolve_path(&t.filename, base_dir);
            if !texture_path.is_file() {
                return Err(SceneError::MissingMaterialTexture {
                    urdf: urdf.to_path_buf(),
                    link: link.to_string(),
                    material: m.name.clone(),
                    texture: texture_path,
                });
            }
            Some(Texture::load(&texture_path)?)
        }
        _ => None,
    };
    Ok(Material { rgba, texture })
}

/// Drawable parts of a visual: primitives tessellated, mesh parts with their material resolved.
/// A mesh part's own (MTL) material wins, tinted by the URDF colour; otherwise the URDF material applies.
pub(crate) fn render_parts(shape: &Shape, material: Option<&Material>) -> Vec<MeshPart> {
    let base = material.cloned().unwrap_or_default();
    let one = |mesh: Arc<TriMesh>| {
        vec![MeshPart {
            mesh,
            material: Some(base.clone()),
        }]
    };
    match shape {
        Shape::Box { size_m } => one(TriMesh::cuboid([
            size_m.x as f32,
            size_m.y as f32,
            size_m.z as f32,
        ])),
        Shape::Cylinder { radius_m, length_m } => one(TriMesh::cylinder(
            *radius_m as f32,
            *length_m as f32,
            CIRCLE_SEGMENTS,
        )),
        Shape::Sphere { radius_m } => one(TriMesh::sphere(
            *radius_m as f32,
            SPHERE_RINGS,
            CIRCLE_SEGMENTS,
        )),
        Shape::Capsule { radius_m, length_m } => one(TriMesh::capsule(
            *radius_m as f32,
            *length_m as f32,
            SPHERE_RINGS,
            CIRCLE_SEGMENTS,
        )),
        Shape::Mesh { parts, .. } => parts
            .iter()
            .map(|p| {
                let material = match (&p.material, material) {
                    (Some(own), Some(urdf)) => Material {
                        rgba: std::array::from_fn(|i| own.rgba[i] * urdf.rgba[i]),
                        texture: own.texture.clone().or_else(|| urdf.texture.clone()),
                    },
                    (Some(own), None) => own.clone(),
                    (None, _) => base.clone(),
                };
                MeshPart {
                    mesh: p.mesh.clone(),
                    material: Some(material),
                }
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nesting_depth_counts_elements_only() {
        let depth = |text: &str| nesting_depth(&roxmltree::Document::parse(text).unwrap());
        assert_eq!(depth("<robot/>"), 1);
        assert_eq!(
            depth(
                "<?xml version=\"1.0\"?><!-- <a><b> --><robot><link name=\"a\"><visual/></link></robot>"
            ),
            3
        );
        let deep = "<a>".repeat(300) + &"</a>".repeat(300);
        assert_eq!(depth(&deep), 300);
        assert_eq!(depth("<a><![CDATA[<b><c>]]> text</a>"), 1);
    }
}
