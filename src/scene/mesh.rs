//! Triangle meshes (positions, normals, uvs) with process-unique ids, and tessellation of URDF primitives.

use std::f32::consts::PI;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use nalgebra::{Point3, Vector3};

static NEXT_MESH_ID: AtomicU64 = AtomicU64::new(1);

/// Identifies a mesh for the renderer's GPU cache; unique within the process.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MeshId(pub u64);

/// An indexed triangle mesh in its own frame (metres). Winding is counter-clockwise seen from outside.
#[derive(Debug)]
pub struct TriMesh {
    pub id: MeshId,
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinates with v = 0 at the top row of the texture.
    pub uvs: Vec<[f32; 2]>,
    pub indices: Vec<u32>,
    /// Closed and wound counter-clockwise seen from outside (our primitives), so back faces may be culled.
    /// Meshes from files make no such promise and are drawn two-sided.
    pub outward_winding: bool,
}

/// Axis-aligned bounds (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub min: Point3<f64>,
    pub max: Point3<f64>,
}

impl Aabb {
    pub fn empty() -> Self {
        Self {
            min: Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY),
            max: Point3::new(f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY),
        }
    }
    pub fn grow(&mut self, p: &Point3<f64>) {
        self.min = self.min.inf(p);
        self.max = self.max.sup(p);
    }
    pub fn merge(&mut self, other: &Aabb) {
        if other.is_empty() {
            return;
        }
        self.grow(&other.min);
        self.grow(&other.max);
    }
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x
    }
    pub fn size(&self) -> Vector3<f64> {
        self.max - self.min
    }
}

impl TriMesh {
    /// Builds a mesh; missing normals are computed from the faces (area-weighted, smooth).
    pub fn new(
        positions: Vec<[f32; 3]>,
        mut normals: Vec<[f32; 3]>,
        mut uvs: Vec<[f32; 2]>,
        indices: Vec<u32>,
    ) -> Arc<Self> {
        if normals.len() != positions.len() {
            normals = smooth_normals(&positions, &indices);
        }
        if uvs.len() != positions.len() {
            uvs = vec![[0.0, 0.0]; positions.len()];
        }
        Arc::new(Self {
            id: MeshId(NEXT_MESH_ID.fetch_add(1, Ordering::Relaxed)),
            positions,
            normals,
            uvs,
            indices,
            outward_winding: false,
        })
    }

    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    pub fn aabb(&self) -> Aabb {
        let mut b = Aabb::empty();
        for p in &self.positions {
            b.grow(&Point3::new(p[0] as f64, p[1] as f64, p[2] as f64));
        }
        b
    }

    /// A copy with every vertex scaled per axis (URDF `<mesh scale>`); normals are transformed by the inverse scale.
    pub fn scaled(&self, scale: [f32; 3]) -> Arc<Self> {
        let positions = self
            .positions
            .iter()
            .map(|p| [p[0] * scale[0], p[1] * scale[1], p[2] * scale[2]])
            .collect();
        let normals = self
            .normals
            .iter()
            .map(|n| {
                let v = Vector3::new(n[0] / scale[0], n[1] / scale[1], n[2] / scale[2]);
                let v = v.try_normalize(1e-12).unwrap_or(Vector3::z());
                [v.x, v.y, v.z]
            })
            .collect();
        let mut indices = self.indices.clone();
        // A negative scale mirrors the mesh: flip winding to keep faces outward.
        if scale.iter().filter(|s| **s < 0.0).count() % 2 == 1 {
            for tri in indices.chunks_exact_mut(3) {
                tri.swap(1, 2);
            }
        }
        let mut mesh = Self::new(positions, normals, self.uvs.clone(), indices);
        Arc::get_mut(&mut mesh).expect("fresh mesh").outward_winding = self.outward_winding;
        mesh
    }

    /// An axis-aligned box centred at the origin.
    pub fn cuboid(size: [f32; 3]) -> Arc<Self> {
        let h = [size[0] / 2.0, size[1] / 2.0, size[2] / 2.0];
        let mut b = Builder::default();
        // Each face: normal axis, sign; the two in-plane axes chosen so (u x v) = outward normal.
        for (axis, sign) in [
            (0usize, 1.0f32),
            (0, -1.0),
            (1, 1.0),
            (1, -1.0),
            (2, 1.0),
            (2, -1.0),
        ] {
            let (ua, va) = ((axis + 1) % 3, (axis + 2) % 3);
            let mut n = [0.0; 3];
            n[axis] = sign;
            let corner = |su: f32, sv: f32| {
                let mut p = [0.0; 3];
                p[axis] = sign * h[axis];
                p[ua] = su * h[ua];
                p[va] = sv * h[va];
                p
            };
            let base = b.positions.len() as u32;
            for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                b.push(corner(su, sv), n, [(su + 1.0) / 2.0, (1.0 - sv) / 2.0]);
            }
            if sign > 0.0 {
                b.quad(base, base + 1, base + 2, base + 3);
            } else {
                b.quad(base, base + 3, base + 2, base + 1);
            }
        }
        b.build()
    }

    /// A cylinder along z centred at the origin (URDF convention).
    pub fn cylinder(radius: f32, length: f32, segments: u32) -> Arc<Self> {
        let mut b = Builder::default();
        let h = length / 2.0;
        for i in 0..=segments {
            let t = i as f32 / segments as f32;
            let (s, c) = (2.0 * PI * t).sin_cos();
            b.push([radius * c, radius * s, -h], [c, s, 0.0], [t, 1.0]);
            b.push([radius * c, radius * s, h], [c, s, 0.0], [t, 0.0]);
        }
        for i in 0..segments {
            let a = 2 * i;
            b.quad(a, a + 2, a + 3, a + 1);
        }
        for (z, nz) in [(h, 1.0f32), (-h, -1.0)] {
            let centre = b.positions.len() as u32;
            b.push([0.0, 0.0, z], [0.0, 0.0, nz], [0.5, 0.5]);
            for i in 0..=segments {
                let (s, c) = (2.0 * PI * i as f32 / segments as f32).sin_cos();
                b.push(
                    [radius * c, radius * s, z],
                    [0.0, 0.0, nz],
                    [0.5 + 0.5 * c, 0.5 - 0.5 * s],
                );
            }
            for i in 0..segments {
                let (p, q) = (centre + 1 + i, centre + 2 + i);
                if nz > 0.0 {
                    b.tri(centre, p, q)
                } else {
                    b.tri(centre, q, p)
                }
            }
        }
        b.build()
    }

    /// A UV sphere centred at the origin.
    pub fn sphere(radius: f32, rings: u32, segments: u32) -> Arc<Self> {
        Self::capsule(radius, 0.0, rings, segments)
    }

    /// A capsule along z: a cylinder of `length` plus two hemispherical caps (total `length + 2 radius`).
    pub fn capsule(radius: f32, length: f32, rings: u32, segments: u32) -> Arc<Self> {
        let mut b = Builder::default();
        let h = length / 2.0;
        let rings = rings.max(2) + rings.max(2) % 2; // even, so the equator splits the caps
        let row = segments + 1;
        for r in 0..=rings {
            let polar = PI * r as f32 / rings as f32; // 0 at +z
            let (sp, cp) = polar.sin_cos();
            let z_offset = if r <= rings / 2 { h } else { -h };
            for i in 0..=segments {
                let t = i as f32 / segments as f32;
                let (s, c) = (2.0 * PI * t).sin_cos();
                let n = [sp * c, sp * s, cp];
                b.push(
                    [radius * n[0], radius * n[1], radius * n[2] + z_offset],
                    n,
                    [t, r as f32 / rings as f32],
                );
            }
            // A capsule duplicates the equator ring: the second copy starts the lower cap.
            if r == rings / 2 && length > 0.0 {
                for i in 0..=segments {
                    let t = i as f32 / segments as f32;
                    let (s, c) = (2.0 * PI * t).sin_cos();
                    b.push([radius * c, radius * s, -h], [c, s, 0.0], [t, 0.5]);
                }
            }
        }
        let total_rows = b.positions.len() as u32 / row;
        for r in 0..total_rows - 1 {
            for i in 0..segments {
                let a = r * row + i;
                let c = a + row;
                b.quad(a, c, c + 1, a + 1);
            }
        }
        b.build_dropping_degenerate()
    }
}

/// Per-vertex normals of an unindexed triangle soup (each vertex takes its face's normal).
pub fn flat_normals(positions: &[[f32; 3]]) -> Vec<[f32; 3]> {
    let mut normals = Vec::with_capacity(positions.len());
    for tri in positions.chunks_exact(3) {
        let a = Vector3::from(tri[0]);
        let n = (Vector3::from(tri[1]) - a).cross(&(Vector3::from(tri[2]) - a));
        let n = n.try_normalize(1e-20).unwrap_or(Vector3::z());
        normals.extend_from_slice(&[[n.x, n.y, n.z]; 3]);
    }
    normals
}

/// Area-weighted vertex normals.
pub fn smooth_normals(positions: &[[f32; 3]], indices: &[u32]) -> Vec<[f32; 3]> {
    let mut acc = vec![Vector3::<f32>::zeros(); positions.len()];
    for tri in indices.chunks_exact(3) {
        let [a, b, c] = [tri[0] as usize, tri[1] as usize, tri[2] as usize];
        if a >= positions.len() || b >= positions.len() || c >= positions.len() {
            continue;
        }
        let pa = Vector3::from(positions[a]);
        let n = (Vector3::from(positions[b]) - pa).cross(&(Vector3::from(positions[c]) - pa));
        for v in [a, b, c] {
            acc[v] += n;
        }
    }
    acc.into_iter()
        .map(|n| {
            let n = n.try_normalize(1e-20).unwrap_or(Vector3::z());
            [n.x, n.y, n.z]
        })
        .collect()
}

#[derive(Default)]
struct Builder {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    uvs: Vec<[f32; 2]>,
    indices: Vec<u32>,
}

impl Builder {
    fn push(&mut self, p: [f32; 3], n: [f32; 3], uv: [f32; 2]) {
        self.positions.push(p);
        self.normals.push(n);
        self.uvs.push(uv);
    }
    fn tri(&mut self, a: u32, b: u32, c: u32) {
        self.indices.extend_from_slice(&[a, b, c]);
    }
    /// Quad a-b-c-d counter-clockwise seen from outside.
    fn quad(&mut self, a: u32, b: u32, c: u32, d: u32) {
        self.tri(a, b, c);
        self.tri(a, c, d);
    }
    fn build(self) -> Arc<TriMesh> {
        let mut mesh = TriMesh::new(self.positions, self.normals, self.uvs, self.indices);
        Arc::get_mut(&mut mesh).expect("fresh mesh").outward_winding = true;
        mesh
    }
    fn build_dropping_degenerate(mut self) -> Arc<TriMesh> {
        let p = &self.positions;
        self.indices = self
            .indices
            .chunks_exact(3)
            .filter(|t| {
                let a = Vector3::from(p[t[0] as usize]);
                (Vector3::from(p[t[1] as usize]) - a)
                    .cross(&(Vector3::from(p[t[2] as usize]) - a))
                    .norm()
                    > 1e-12
            })
            .flatten()
            .copied()
            .collect();
        self.build()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Signed volume by the divergence theorem: positive iff faces point outward.
    fn volume(m: &TriMesh) -> f64 {
        m.indices
            .chunks_exact(3)
            .map(|t| {
                let [a, b, c] = [t[0], t[1], t[2]]
                    .map(|i| Vector3::from(m.positions[i as usize]).cast::<f64>());
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum()
    }

    #[test]
    fn primitive_volumes_and_bounds_match_formulas() {
        let b = TriMesh::cuboid([0.1, 0.2, 0.3]);
        assert!((volume(&b) - 0.006).abs() < 1e-9, "{}", volume(&b));
        let s = b.aabb().size();
        assert!((s.x - 0.1).abs() < 1e-6 && (s.y - 0.2).abs() < 1e-6 && (s.z - 0.3).abs() < 1e-6);

        let c = TriMesh::cylinder(0.05, 0.2, 64);
        let exact = std::f64::consts::PI * 0.05f64.powi(2) * 0.2;
        assert!(
            (volume(&c) - exact).abs() / exact < 0.01,
            "{} vs {exact}",
            volume(&c)
        );

        let sp = TriMesh::sphere(0.1, 32, 64);
        let exact = 4.0 / 3.0 * std::f64::consts::PI * 0.001;
        assert!(
            (volume(&sp) - exact).abs() / exact < 0.01,
            "{} vs {exact}",
            volume(&sp)
        );

        let cap = TriMesh::capsule(0.02, 0.1, 32, 64);
        let exact = std::f64::consts::PI * 0.0004 * 0.1
            + 4.0 / 3.0 * std::f64::consts::PI * 0.02f64.powi(3);
        assert!(
            (volume(&cap) - exact).abs() / exact < 0.01,
            "{} vs {exact}",
            volume(&cap)
        );
        assert!((cap.aabb().size().z - 0.14).abs() < 1e-6);
    }

    #[test]
    fn mirrored_scale_keeps_faces_outward() {
        let b = TriMesh::cuboid([0.1, 0.1, 0.1]).scaled([-2.0, 1.0, 1.0]);
        assert!(volume(&b) > 0.0);
    }
}
