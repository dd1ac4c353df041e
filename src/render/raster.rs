//! Triangle rasterisation by the rules a GPU follows: clipping to the near and far planes, coverage
//! sampled at pixel centres on an 8-bit sub-pixel grid with the top-left fill rule, a `Less` depth
//! test on the screen-linear NDC depth, and perspective-correct barycentrics.
//!
//! Coordinates: clip space as wgpu defines it (NDC x right, y up, z in [0, 1]); framebuffer pixels
//! with the origin at the top-left corner and y down. A triangle is front-facing when it is
//! counter-clockwise in NDC, wgpu's default.

/// Sub-pixel bits of the snapped vertex positions (Vulkan asks for at least 4; Mesa uses 8).
const SUBPIXEL_BITS: u32 = 8;
const SUBPIXEL: f32 = (1 << SUBPIXEL_BITS) as f32;
const HALF_PIXEL: i64 = 1 << (SUBPIXEL_BITS - 1);

/// The rows a rasterisation may write (a band of the framebuffer), and the framebuffer's size.
#[derive(Debug, Clone, Copy)]
pub struct Viewport {
    pub width: u32,
    pub height: u32,
    /// First row of the band, inclusive.
    pub row_begin: u32,
    /// Last row of the band, exclusive.
    pub row_end: u32,
}

/// A covered pixel that passed the depth test (its depth is already written).
#[derive(Debug, Clone, Copy)]
pub struct Fragment {
    /// Index into the band's buffers: `(y - row_begin) * width + x`.
    pub index: usize,
    /// Perspective-correct weights of the three input vertices (they sum to 1).
    pub weights: [f32; 3],
    pub front_facing: bool,
}

/// A polygon vertex after clipping: clip position and its weights of the three input vertices.
#[derive(Debug, Clone, Copy)]
struct ClipVertex {
    clip: [f32; 4],
    weights: [f32; 3],
}

fn lerp_vertex(a: &ClipVertex, b: &ClipVertex, t: f32) -> ClipVertex {
    ClipVertex {
        clip: std::array::from_fn(|i| a.clip[i] + (b.clip[i] - a.clip[i]) * t),
        weights: std::array::from_fn(|i| a.weights[i] + (b.weights[i] - a.weights[i]) * t),
    }
}

/// Sutherland-Hodgman against one plane `distance(v) >= 0`. A crossing is always interpolated from
/// the inside vertex to the outside one, so two triangles sharing a cut edge get the same point.
fn clip_polygon(
    polygon: &[ClipVertex],
    distance: impl Fn(&[f32; 4]) -> f32,
    out: &mut Vec<ClipVertex>,
) {
    out.clear();
    for (i, current) in polygon.iter().enumerate() {
        let next = &polygon[(i + 1) % polygon.len()];
        let (dc, dn) = (distance(&current.clip), distance(&next.clip));
        if dc >= 0.0 {
            out.push(*current);
        }
        if (dc >= 0.0) != (dn >= 0.0) {
            out.push(if dc >= 0.0 {
                lerp_vertex(current, next, dc / (dc - dn))
            } else {
                lerp_vertex(next, current, dn / (dn - dc))
            });
        }
    }
}

/// How far outside the viewport (in viewport widths, NDC units) x and y may reach before a
/// triangle is clipped there too: keeps the fixed-point edge functions far from overflow.
const GUARD_BAND: f32 = 8.0;

const LEFT: u8 = 1;
const RIGHT: u8 = 2;
const BELOW: u8 = 4;
const ABOVE: u8 = 8;
const NEAR: u8 = 16;
const FAR: u8 = 32;
const BEYOND_GUARD: u8 = 64;
const OUTSIDE_VIEW: u8 = LEFT | RIGHT | BELOW | ABOVE | NEAR | FAR;
const NEEDS_CLIP: u8 = NEAR | FAR | BEYOND_GUARD;

/// Which planes a clip-space vertex lies outside of, one bit each.
fn outcode(c: [f32; 4]) -> u8 {
    let [x, y, z, w] = c;
    let mut code = 0;
    for (outside, bit) in [
        (x < -w, LEFT),
        (x > w, RIGHT),
        (y < -w, BELOW),
        (y > w, ABOVE),
        (z < 0.0, NEAR),
        (z > w, FAR),
        (
            x.abs() > GUARD_BAND * w || y.abs() > GUARD_BAND * w,
            BEYOND_GUARD,
        ),
    ] {
        if outside {
            code |= bit;
        }
    }
    code
}

/// Rasterises one triangle given in clip space into `depth` (the band's NDC depth buffer), calling
/// `shade` for every fragment nearer than what the buffer held. Back faces are skipped when
/// `cull_back_faces`.
pub fn rasterize_triangle(
    clip: [[f32; 4]; 3],
    viewport: Viewport,
    cull_back_faces: bool,
    depth: &mut [f32],
    mut shade: impl FnMut(Fragment),
) {
    // A vertex that is not a number (a body the physics lost) has no place to be drawn.
    if clip.iter().flatten().any(|v| !v.is_finite()) {
        return;
    }
    let codes = clip.map(outcode);
    // Wholly outside one of the six view planes: nothing to draw.
    if codes[0] & codes[1] & codes[2] & OUTSIDE_VIEW != 0 {
        return;
    }
    let input: [ClipVertex; 3] = std::array::from_fn(|i| ClipVertex {
        clip: clip[i],
        weights: std::array::from_fn(|j| (i == j) as u8 as f32),
    });
    // The near and far planes always clip; x and y only beyond the guard band (inside it the
    // viewport bounds the pixels and w is at least the near distance once clipped).
    if (codes[0] | codes[1] | codes[2]) & NEEDS_CLIP == 0 {
        rasterize_clipped(&input, viewport, cull_back_faces, depth, &mut shade);
        return;
    }
    let planes: [fn(&[f32; 4]) -> f32; 6] = [
        |c| c[2],
        |c| c[3] - c[2],
        |c| GUARD_BAND * c[3] - c[0],
        |c| GUARD_BAND * c[3] + c[0],
        |c| GUARD_BAND * c[3] - c[1],
        |c| GUARD_BAND * c[3] + c[1],
    ];
    let (mut polygon, mut scratch) = (Vec::with_capacity(9), Vec::with_capacity(9));
    polygon.extend_from_slice(&input);
    for plane in planes {
        clip_polygon(&polygon, plane, &mut scratch);
        std::mem::swap(&mut polygon, &mut scratch);
        if polygon.len() < 3 {
            return;
        }
    }
    for i in 1..polygon.len() - 1 {
        rasterize_clipped(
            &[polygon[0], polygon[i], polygon[i + 1]],
            viewport,
            cull_back_faces,
            depth,
            &mut shade,
        );
    }
}

/// A vertex on the framebuffer: snapped position, NDC depth, 1/w and its weights.
#[derive(Debug, Clone, Copy)]
struct ScreenVertex {
    x: i64,
    y: i64,
    z: f32,
    inv_w: f32,
    weights: [f32; 3],
}

fn to_screen(v: &ClipVertex, width: u32, height: u32) -> ScreenVertex {
    let inv_w = 1.0 / v.clip[3];
    let (nx, ny) = (v.clip[0] * inv_w, v.clip[1] * inv_w);
    let x = (nx + 1.0) * 0.5 * width as f32;
    let y = (1.0 - ny) * 0.5 * height as f32;
    ScreenVertex {
        x: (x * SUBPIXEL).round() as i64,
        y: (y * SUBPIXEL).round() as i64,
        z: v.clip[2] * inv_w,
        inv_w,
        weights: v.weights,
    }
}

/// Edge `a -> b` at the point `(px, py)`, all in sub-pixel units; positive on the inside once the
/// triangle is ordered with positive area.
fn edge(a: &ScreenVertex, b: &ScreenVertex, px: i64, py: i64) -> i64 {
    (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x)
}

/// Top-left rule (y down, positive area): a pixel centre exactly on an edge belongs to the
/// triangle when the edge is a top edge (horizontal, inside below) or a left edge (going up).
fn owns_ties(a: &ScreenVertex, b: &ScreenVertex) -> bool {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    dy < 0 || (dy == 0 && dx > 0)
}

// Inlined so the caller's shading closure is inlined into the pixel loop (without it the CPU
// renderer was 1.7x slower).
#[inline(always)]
fn rasterize_clipped(
    vertices: &[ClipVertex; 3],
    viewport: Viewport,
    cull_back_faces: bool,
    depth: &mut [f32],
    shade: &mut impl FnMut(Fragment),
) {
    let Viewport {
        width,
        height,
        row_begin,
        row_end,
    } = viewport;
    let mut v = vertices.map(|c| to_screen(&c, width, height));
    let area = edge(&v[0], &v[1], v[2].x, v[2].y);
    if area == 0 {
        return;
    }
    // Counter-clockwise in NDC (y up) is clockwise on the framebuffer (y down): negative area.
    let front_facing = area < 0;
    if cull_back_faces && !front_facing {
        return;
    }
    if area < 0 {
        v.swap(1, 2);
    }
    let area = area.abs() as f32;
    let bias: [i64; 3] =
        [(1, 2), (2, 0), (0, 1)].map(|(a, b)| -((!owns_ties(&v[a], &v[b])) as i64));

    // Pixels whose centre (x + 0.5, y + 0.5) can be covered, within the band.
    let min_x = v.iter().map(|p| p.x).min().unwrap();
    let max_x = v.iter().map(|p| p.x).max().unwrap();
    let min_y = v.iter().map(|p| p.y).min().unwrap();
    let max_y = v.iter().map(|p| p.y).max().unwrap();
    let first = |lo: i64| (lo - HALF_PIXEL + (1 << SUBPIXEL_BITS) - 1) >> SUBPIXEL_BITS;
    let last = |hi: i64| (hi - HALF_PIXEL) >> SUBPIXEL_BITS;
    let x0 = first(min_x).max(0);
    let x1 = last(max_x).min(width as i64 - 1);
    let y0 = first(min_y).max(row_begin as i64);
    let y1 = last(max_y).min(row_end as i64 - 1);
    if x0 > x1 || y0 > y1 {
        return;
    }
    let step = 1i64 << SUBPIXEL_BITS;
    let centre = |p: i64| (p << SUBPIXEL_BITS) + HALF_PIXEL;
    for py in y0..=y1 {
        let cy = centre(py);
        let cx0 = centre(x0);
        let mut e = [
            edge(&v[1], &v[2], cx0, cy),
            edge(&v[2], &v[0], cx0, cy),
            edge(&v[0], &v[1], cx0, cy),
        ];
        let de = [
            -(v[2].y - v[1].y) * step,
            -(v[0].y - v[2].y) * step,
            -(v[1].y - v[0].y) * step,
        ];
        let row = (py - row_begin as i64) as usize * width as usize;
        for px in x0..=x1 {
            if e[0] + bias[0] >= 0 && e[1] + bias[1] >= 0 && e[2] + bias[2] >= 0 {
                let l = [e[0] as f32 / area, e[1] as f32 / area, e[2] as f32 / area];
                let z = l[0] * v[0].z + l[1] * v[1].z + l[2] * v[2].z;
                let index = row + px as usize;
                if z < depth[index] {
                    depth[index] = z;
                    let p = [l[0] * v[0].inv_w, l[1] * v[1].inv_w, l[2] * v[2].inv_w];
                    let sum = p[0] + p[1] + p[2];
                    let weights = std::array::from_fn(|k| {
                        (p[0] * v[0].weights[k] + p[1] * v[1].weights[k] + p[2] * v[2].weights[k])
                            / sum
                    });
                    shade(Fragment {
                        index,
                        weights,
                        front_facing,
                    });
                }
            }
            for k in 0..3 {
                e[k] += de[k];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn viewport(width: u32, height: u32) -> Viewport {
        Viewport {
            width,
            height,
            row_begin: 0,
            row_end: height,
        }
    }

    /// Covered pixels of a triangle given in pixel coordinates at depth 0.5, w = 1.
    fn coverage(points: [[f32; 2]; 3], width: u32, height: u32, cull: bool) -> Vec<bool> {
        let clip = points.map(|[x, y]| {
            [
                x / width as f32 * 2.0 - 1.0,
                1.0 - y / height as f32 * 2.0,
                0.5,
                1.0,
            ]
        });
        let mut depth = vec![1.0; (width * height) as usize];
        let mut covered = vec![false; depth.len()];
        rasterize_triangle(clip, viewport(width, height), cull, &mut depth, |f| {
            covered[f.index] = true
        });
        covered
    }

    #[test]
    fn two_triangles_sharing_an_edge_cover_each_pixel_once() {
        // A square split along its diagonal, whose edges run through pixel centres.
        let (w, h) = (8, 8);
        let a = coverage([[1.5, 1.5], [6.5, 1.5], [6.5, 6.5]], w, h, false);
        let b = coverage([[1.5, 1.5], [6.5, 6.5], [1.5, 6.5]], w, h, false);
        let both = a.iter().zip(&b).filter(|(a, b)| **a && **b).count();
        let either = a.iter().zip(&b).filter(|(a, b)| **a || **b).count();
        assert_eq!(both, 0, "a shared edge is owned by one triangle");
        // Centres 1.5..6.5 on a side: the top and left edges are in, the bottom and right out.
        assert_eq!(either, 25);
        assert!(
            a[8 + 1] || b[8 + 1],
            "top-left corner pixel (1, 1) is covered"
        );
        assert!(
            !a[6 * 8 + 6] && !b[6 * 8 + 6],
            "bottom-right pixel (6, 6) is not"
        );
    }

    #[test]
    fn winding_decides_front_faces_and_culling() {
        // Screen (0,0) -> (0,4) -> (4,0) (y down) is NDC (-1,1) -> (-1,-1) -> (1,1): counter-clockwise
        // there, a front face; the reverse order is a back face.
        let front = coverage([[0.0, 0.0], [0.0, 4.0], [4.0, 0.0]], 4, 4, true);
        let back = coverage([[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]], 4, 4, true);
        assert!(front.iter().any(|&c| c), "front face drawn");
        assert!(back.iter().all(|&c| !c), "back face culled");
    }

    #[test]
    fn nearer_fragment_wins_and_weights_sum_to_one() {
        let vp = viewport(4, 4);
        let mut depth = vec![1.0; 16];
        let quad = |z: f32| {
            [
                [-1.0, 1.0, z, 1.0],
                [3.0, 1.0, z, 1.0],
                [-1.0, -3.0, z, 1.0],
            ]
        };
        let mut hits = 0;
        rasterize_triangle(quad(0.3), vp, false, &mut depth, |f| {
            hits += 1;
            assert!((f.weights.iter().sum::<f32>() - 1.0).abs() < 1e-5);
        });
        assert_eq!(hits, 16);
        let mut behind = 0;
        rasterize_triangle(quad(0.6), vp, false, &mut depth, |_| behind += 1);
        assert_eq!(behind, 0, "a farther triangle is hidden");
        assert!(depth.iter().all(|&d| (d - 0.3).abs() < 1e-6));
    }

    #[test]
    fn a_triangle_through_the_near_plane_is_clipped_not_dropped() {
        // One vertex behind the camera (z < 0, w small); the rest in front.
        let vp = viewport(16, 16);
        let mut depth = vec![1.0; 256];
        let mut hits = 0;
        rasterize_triangle(
            [
                [-0.5, -0.5, 0.5, 1.0],
                [0.5, -0.5, 0.5, 1.0],
                [0.0, 0.5, -0.2, 0.1],
            ],
            vp,
            false,
            &mut depth,
            |f| {
                hits += 1;
                assert!(f.weights.iter().all(|w| (-1e-4..=1.0001).contains(w)));
            },
        );
        assert!(hits > 0);
        assert!(depth.iter().all(|&d| d >= 0.0));
    }

    #[test]
    fn a_huge_triangle_is_clipped_to_the_guard_band_and_still_covers_the_view() {
        // Vertices 1e7 viewport widths away (1e10 sub-pixels): without the guard band the edge
        // functions' products would overflow i64.
        let vp = viewport(8, 8);
        let mut depth = vec![1.0; 64];
        let mut hits = 0;
        rasterize_triangle(
            [
                [-1e7, -1e7, 0.5, 1.0],
                [3e7, -1e7, 0.5, 1.0],
                [-1e7, 3e7, 0.5, 1.0],
            ],
            vp,
            false,
            &mut depth,
            |_| hits += 1,
        );
        assert_eq!(hits, 64);
    }

    #[test]
    fn nan_vertices_draw_nothing() {
        let mut depth = vec![1.0; 16];
        let mut hits = 0;
        let nan = f32::NAN;
        rasterize_triangle(
            [
                [nan, 0.0, 0.5, 1.0],
                [1.0, 0.0, 0.5, 1.0],
                [0.0, 1.0, 0.5, 1.0],
            ],
            viewport(4, 4),
            false,
            &mut depth,
            |_| hits += 1,
        );
        assert_eq!(hits, 0);
    }

    #[test]
    fn perspective_correct_weights_follow_one_over_w() {
        // NDC A = (-1, -1) at w = 1, B = (3, -1) at w = 3, C = (-1, 3) at w = 1. Pixel 0's centre
        // is NDC (-0.5, 0): screen weights A 0.625, B 0.125, C 0.25, so B's perspective-correct
        // weight is (0.125 / 3) / (0.625 + 0.125 / 3 + 0.25).
        let vp = viewport(2, 1);
        let mut depth = vec![1.0; 2];
        let mut seen = Vec::new();
        rasterize_triangle(
            [
                [-1.0, -1.0, 0.5, 1.0],
                [9.0, -3.0, 1.5, 3.0],
                [-1.0, 3.0, 0.5, 1.0],
            ],
            vp,
            false,
            &mut depth,
            |f| seen.push(f),
        );
        assert_eq!(seen.len(), 2);
        let expected_b = (0.125 / 3.0) / (0.625 + 0.125 / 3.0 + 0.25);
        assert!(
            (seen[0].weights[1] - expected_b).abs() < 1e-5,
            "{:?}",
            seen[0].weights
        );
    }
}
