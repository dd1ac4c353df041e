//! Mesh files: OBJ (tobj, with MTL diffuse colour and `map_Kd` texture; each object/material group a part) and STL.

use std::path::Path;

use super::description::{Material, MeshPart};
use super::error::{SceneError, SceneResult};
use super::mesh::TriMesh;
use super::texture::Texture;

/// Loads a mesh file into parts, scaled per axis.
pub fn load_mesh_file(path: &Path, scale: [f32; 3]) -> SceneResult<Vec<MeshPart>> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let parts = match extension.as_str() {
        "obj" => load_obj(path)?,
        "stl" => load_stl(path)?,
        _ => {
            return Err(SceneError::UnsupportedMesh {
                path: path.to_path_buf(),
                extension,
            });
        }
    };
    if scale == [1.0, 1.0, 1.0] {
        return Ok(parts);
    }
    Ok(parts
        .into_iter()
        .map(|p| MeshPart {
            mesh: p.mesh.scaled(scale),
            material: p.material,
        })
        .collect())
}

fn load_obj(path: &Path) -> SceneResult<Vec<MeshPart>> {
    if !path.is_file() {
        return Err(SceneError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
        });
    }
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    let (models, materials) = tobj::load_obj(path, &options).map_err(|e| SceneError::BadMesh {
        path: path.to_path_buf(),
        message: format!("not a readable OBJ text file (tobj: {e})"),
    })?;
    let materials = match materials {
        Ok(m) => m,
        Err(e) => {
            tracing::warn!(mesh = %path.display(), "cannot load the OBJ's material library ({e}); using the URDF colour");
            Vec::new()
        }
    };
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut resolved: Vec<Option<Material>> = Vec::with_capacity(materials.len());
    for m in &materials {
        let rgb = m.diffuse.unwrap_or([1.0, 1.0, 1.0]);
        let texture = match &m.diffuse_texture {
            Some(name) if !name.trim().is_empty() => {
                let texture_path = dir.join(name.trim());
                if !texture_path.is_file() {
                    return Err(SceneError::MissingTexture {
                        mesh: path.to_path_buf(),
                        texture: texture_path,
                    });
                }
                Some(Texture::load(&texture_path)?)
            }
            _ => None,
        };
        resolved.push(Some(Material {
            rgba: [rgb[0], rgb[1], rgb[2], m.dissolve.unwrap_or(1.0)],
            texture,
        }));
    }
    let mut parts = Vec::new();
    for model in models {
        let mesh = &model.mesh;
        if mesh.indices.is_empty() {
            continue;
        }
        let positions: Vec<[f32; 3]> = mesh
            .positions
            .chunks_exact(3)
            .map(|p| [p[0], p[1], p[2]])
            .collect();
        if let Some(bad) = mesh
            .indices
            .iter()
            .find(|&&i| i as usize >= positions.len())
        {
            return Err(SceneError::BadMesh {
                path: path.to_path_buf(),
                message: format!(
                    "object '{}' has index {bad} but only {} vertices",
                    model.name,
                    positions.len()
                ),
            });
        }
        let normals: Vec<[f32; 3]> = mesh
            .normals
            .chunks_exact(3)
            .map(|n| [n[0], n[1], n[2]])
            .collect();
        // OBJ's v runs bottom to top; textures are stored top row first.
        let uvs: Vec<[f32; 2]> = mesh
            .texcoords
            .chunks_exact(2)
            .map(|t| [t[0], 1.0 - t[1]])
            .collect();
        let material = mesh
            .material_id
            .and_then(|i| resolved.get(i).cloned().flatten());
        check_triangles(path, &model.name, &positions, &mesh.indices)?;
        parts.push(MeshPart {
            mesh: TriMesh::new(positions, normals, uvs, mesh.indices.clone()),
            material,
        });
    }
    if parts.is_empty() {
        return Err(SceneError::BadMesh {
            path: path.to_path_buf(),
            message: "no triangles: no face (f) lines with three or more vertices".into(),
        });
    }
    Ok(parts)
}

fn load_stl(path: &Path) -> SceneResult<Vec<MeshPart>> {
    let mut file = std::fs::File::open(path).map_err(|source| SceneError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let stl = stl_io::read_stl(&mut file).map_err(|e| SceneError::BadMesh {
        path: path.to_path_buf(),
        message: format!("not a readable STL file, ASCII or binary ({e})"),
    })?;
    // Flat shading: STL carries one normal per face.
    let mut positions = Vec::with_capacity(stl.faces.len() * 3);
    let mut indices = Vec::with_capacity(stl.faces.len() * 3);
    for face in &stl.faces {
        for &v in &face.vertices {
            let Some(p) = stl.vertices.get(v) else {
                return Err(SceneError::BadMesh {
                    path: path.to_path_buf(),
                    message: format!("face refers to vertex {v} of {}", stl.vertices.len()),
                });
            };
            indices.push(positions.len() as u32);
            positions.push([p[0], p[1], p[2]]);
        }
    }
    check_triangles(path, "solid", &positions, &indices)?;
    let normals = super::mesh::flat_normals(&positions);
    Ok(vec![MeshPart {
        mesh: TriMesh::new(positions, normals, Vec::new(), indices),
        material: None,
    }])
}

/// Every vertex a triangle uses must be finite, no triangle may use one vertex twice, and the part
/// must have some area (scanned meshes keep a few zero-area slivers, which are harmless).
fn check_triangles(
    path: &Path,
    part: &str,
    positions: &[[f32; 3]],
    indices: &[u32],
) -> SceneResult<()> {
    let bad = |message: String| SceneError::BadMesh {
        path: path.to_path_buf(),
        message: format!("'{part}': {message}"),
    };
    let mut area2 = 0.0f64;
    for (t, tri) in indices.chunks_exact(3).enumerate() {
        let [a, b, c] = [tri[0], tri[1], tri[2]];
        if a == b || b == c || a == c {
            return Err(bad(format!(
                "triangle {t} uses a vertex twice ({a} {b} {c})"
            )));
        }
        let v = [a, b, c].map(|i| positions[i as usize].map(f64::from));
        if let Some(p) = v.iter().find(|p| !p.iter().all(|x| x.is_finite())) {
            return Err(bad(format!(
                "triangle {t} has a vertex that is not a finite number ({p:?})"
            )));
        }
        let e1 = nalgebra::Vector3::from(v[1]) - nalgebra::Vector3::from(v[0]);
        let e2 = nalgebra::Vector3::from(v[2]) - nalgebra::Vector3::from(v[0]);
        area2 += e1.cross(&e2).norm();
    }
    if area2 <= 0.0 {
        return Err(bad(format!(
            "all {} triangles have zero area",
            indices.len() / 3
        )));
    }
    Ok(())
}
