//! Winograd F(2x2, 3x3) convolution for inference: a 3x3 "same" convolution (bias and optional ReLU
//! fused) as 16 GEMMs over transformed 4x4 input tiles, 4 multiplies per output instead of 9.
//!
//! Lavin & Gray, "Fast Algorithms for Convolutional Neural Networks" (2016): `Y = Aᵀ[(G g Gᵀ) ⊙
//! (Bᵀ d B)]A` for each 2x2 output tile `Y`, its 4x4 input patch `d` and the 3x3 filter `g`. The
//! transforms only add and halve, so the result differs from the direct sum by rounding alone
//! (about 1e-6 relative in f32). Forward only: training keeps [`super::fast_conv`], whose gradients
//! are checked against PyTorch's.

use std::cell::RefCell;

use candle_core::{CpuStorage, CustomOp3, Layout, Result, Shape, Tensor};
use gemm::Parallelism;
use rayon::prelude::*;

use super::fast_conv::{Geometry, contiguous_f32, dims_checked_3x3, gemm_f32};

/// Positions in a transformed tile (4 x 4).
const XI: usize = 16;

/// 2x2 output tiles per block: the transformed inputs and products of one block (`16 x C x tiles`
/// and `16 x O x tiles` floats) stay in the caches, and each GEMM is still wide enough to be efficient.
const BLOCK_TILES: usize = 256;

thread_local! {
    /// Transformed-input and product scratch, reused across blocks, layers and calls on each thread.
    static SCRATCH: RefCell<Vec<f32>> = const { RefCell::new(Vec::new()) };
}

/// `U = G g Gᵀ` for every filter: `16 x O x C`, position-major (`u[(xi * O + o) * C + c]`).
fn transform_filters(weight: &[f32], o: usize, c: usize) -> Vec<f32> {
    let mut u = vec![0f32; XI * o * c];
    for oi in 0..o {
        for ci in 0..c {
            let g = &weight[(oi * c + ci) * 9..(oi * c + ci + 1) * 9];
            // G g: 4 x 3.
            let mut gg = [[0f32; 3]; 4];
            for j in 0..3 {
                let (g0, g1, g2) = (g[j], g[3 + j], g[6 + j]);
                gg[0][j] = g0;
                gg[1][j] = 0.5 * (g0 + g1 + g2);
                gg[2][j] = 0.5 * (g0 - g1 + g2);
                gg[3][j] = g2;
            }
            // (G g) Gᵀ: 4 x 4.
            for (i, row) in gg.iter().enumerate() {
                let [r0, r1, r2] = *row;
                let values = [r0, 0.5 * (r0 + r1 + r2), 0.5 * (r0 - r1 + r2), r2];
                for (j, value) in values.into_iter().enumerate() {
                    u[((i * 4 + j) * o + oi) * c + ci] = value;
                }
            }
        }
    }
    u
}

/// The horizontal half of `Bᵀ d B` for one input row and every tile of a tile row: `h[j][tx]` is
/// element `j` of `(d0 - d2, d1 + d2, d2 - d1, d1 - d3)` with `d_q = row[2 tx - 1 + q]` (zero outside).
/// `even`/`odd` are scratch of `tiles_x + 1` values each.
fn transform_row(row: Option<&[f32]>, even: &mut [f32], odd: &mut [f32], h: &mut [&mut [f32]; 4]) {
    let Some(row) = row else {
        h.iter_mut().for_each(|hj| hj.fill(0.0));
        return;
    };
    // Padded row p = [0, row..., 0, 0]: even[k] = p[2k], odd[k] = p[2k + 1].
    let w = row.len();
    for (k, (e, o)) in even.iter_mut().zip(odd.iter_mut()).enumerate() {
        let (pe, po) = (2 * k, 2 * k + 1);
        *e = if pe >= 1 && pe <= w { row[pe - 1] } else { 0.0 };
        *o = if po <= w { row[po - 1] } else { 0.0 };
    }
    let tiles_x = even.len() - 1;
    let [h0, h1, h2, h3] = h;
    for tx in 0..tiles_x {
        let (d0, d1, d2, d3) = (even[tx], odd[tx], even[tx + 1], odd[tx + 1]);
        h0[tx] = d0 - d2;
        h1[tx] = d1 + d2;
        h2[tx] = d2 - d1;
        h3[tx] = d1 - d3;
    }
}

/// `Aᵀ m A` for every tile of a tile row: `m[xi]` holds product `xi` of each tile (`tiles_x`
/// values); writes the two output rows (`out_rows[dy]`, `w` values each, `None` past the bottom edge)
/// with `bias` added and the ReLU applied if asked. `t` is scratch of `4 x 2 x tiles_x` values.
fn inverse_transform_row(
    m: [&[f32]; XI],
    bias: f32,
    relu: bool,
    t: &mut [f32],
    out_rows: [Option<&mut [f32]>; 2],
) {
    let tiles_x = m[0].len();
    let (t0, t1) = t.split_at_mut(4 * tiles_x);
    // Aᵀ m: combine the rows of each 4x4 tile.
    for j in 0..4 {
        let (a, b, c, d) = (m[j], m[4 + j], m[8 + j], m[12 + j]);
        let (r0, r1) = (
            &mut t0[j * tiles_x..(j + 1) * tiles_x],
            &mut t1[j * tiles_x..(j + 1) * tiles_x],
        );
        for tx in 0..tiles_x {
            r0[tx] = a[tx] + b[tx] + c[tx];
            r1[tx] = b[tx] - c[tx] - d[tx];
        }
    }
    // (Aᵀ m) A: combine the columns, interleaving even and odd output pixels.
    for (rows, out) in [&*t0, &*t1].into_iter().zip(out_rows) {
        let Some(out) = out else { continue };
        let (c0, c1, c2, c3) = (
            &rows[..tiles_x],
            &rows[tiles_x..2 * tiles_x],
            &rows[2 * tiles_x..3 * tiles_x],
            &rows[3 * tiles_x..],
        );
        let w = out.len();
        let activate = |v: f32| if relu { v.max(0.0) } else { v };
        for (tx, pair) in out.chunks_mut(2).enumerate() {
            pair[0] = activate(c0[tx] + c1[tx] + c2[tx] + bias);
            if let Some(second) = pair.get_mut(1) {
                *second = activate(c1[tx] - c2[tx] - c3[tx] + bias);
            }
        }
        debug_assert_eq!(w.div_ceil(2), tiles_x);
    }
}

/// Four disjoint `len`-long slices of `data` at increasing `starts`.
fn disjoint_rows(data: &mut [f32], starts: [usize; 4], len: usize) -> [&mut [f32]; 4] {
    let (_, rest) = data.split_at_mut(starts[0]);
    let (r0, rest) = rest.split_at_mut(starts[1] - starts[0]);
    let (r1, rest) = rest.split_at_mut(starts[2] - starts[1]);
    let (r2, r3) = rest.split_at_mut(starts[3] - starts[2]);
    [
        &mut r0[..len],
        &mut r1[..len],
        &mut r2[..len],
        &mut r3[..len],
    ]
}

/// Runs `f` with this thread's scratch buffer grown to at least `len` values.
fn with_scratch<R>(len: usize, f: impl FnOnce(&mut [f32]) -> R) -> R {
    SCRATCH.with(|cell| {
        let mut buf = cell.borrow_mut();
        if buf.len() < len {
            buf.resize(len, 0.0);
        }
        f(&mut buf[..len])
    })
}

/// The convolution of one image `x_n` (`C x H x W`) into `out_n` (`O x H x W`), `u` from
/// [`transform_filters`].
#[allow(clippy::too_many_arguments)]
fn convolve_image(
    x_n: &[f32],
    u: &[f32],
    bias: &[f32],
    g: Geometry,
    relu: bool,
    par: Parallelism,
    out_n: &mut [f32],
) {
    let Geometry { c, o, h, w } = g;
    let hw = h * w;
    let (tiles_y, tiles_x) = (h.div_ceil(2), w.div_ceil(2));
    let rows_per_block = (BLOCK_TILES / tiles_x).clamp(1, tiles_y);
    let block_max = rows_per_block * tiles_x;
    // Row scratch: even/odd (2 x (tiles_x + 1)), 4 rows x 4 horizontal transforms, the inverse's 8 rows.
    let row_scratch = 2 * (tiles_x + 1) + 16 * tiles_x + 8 * tiles_x;
    with_scratch(XI * (c + o) * block_max + row_scratch, |scratch| {
        let (v_all, rest) = scratch.split_at_mut(XI * c * block_max);
        let (m_all, rest) = rest.split_at_mut(XI * o * block_max);
        let (even, rest) = rest.split_at_mut(tiles_x + 1);
        let (odd, rest) = rest.split_at_mut(tiles_x + 1);
        let (hrows, inverse) = rest.split_at_mut(16 * tiles_x);
        for ty0 in (0..tiles_y).step_by(rows_per_block) {
            let ty1 = (ty0 + rows_per_block).min(tiles_y);
            let tb = (ty1 - ty0) * tiles_x;
            let v = &mut v_all[..XI * c * tb];
            let m = &mut m_all[..XI * o * tb];
            for ci in 0..c {
                let plane = &x_n[ci * hw..(ci + 1) * hw];
                for ty in ty0..ty1 {
                    // Horizontal transforms of the tile row's 4 input rows (2 ty - 1 ..= 2 ty + 2).
                    let mut hr = hrows.chunks_mut(tiles_x);
                    let mut hrs: [[&mut [f32]; 4]; 4] = std::array::from_fn(|_| {
                        std::array::from_fn(|_| hr.next().expect("16 rows of scratch"))
                    });
                    for (r, h_r) in hrs.iter_mut().enumerate() {
                        let y = 2 * ty as isize - 1 + r as isize;
                        let row = (y >= 0 && y < h as isize)
                            .then(|| &plane[y as usize * w..(y as usize + 1) * w]);
                        transform_row(row, even, odd, h_r);
                    }
                    // Vertical half: combine rows, straight into each position's slice of v.
                    let t0 = (ty - ty0) * tiles_x;
                    for j in 0..4 {
                        let (a, b, cc, d) = (&*hrs[0][j], &*hrs[1][j], &*hrs[2][j], &*hrs[3][j]);
                        let start = |i: usize| ((i * 4 + j) * c + ci) * tb + t0;
                        let [v0, v1, v2, v3] =
                            disjoint_rows(v, [start(0), start(1), start(2), start(3)], tiles_x);
                        for tx in 0..tiles_x {
                            v0[tx] = a[tx] - cc[tx];
                            v1[tx] = b[tx] + cc[tx];
                            v2[tx] = cc[tx] - b[tx];
                            v3[tx] = b[tx] - d[tx];
                        }
                    }
                }
            }
            for xi in 0..XI {
                // m[xi] (o x tb) = u[xi] (o x c) * v[xi] (c x tb)
                gemm_f32(
                    (o, tb, c),
                    &mut m[xi * o * tb..(xi + 1) * o * tb],
                    tb,
                    false,
                    &u[xi * o * c..(xi + 1) * o * c],
                    (c, 1),
                    &v[xi * c * tb..(xi + 1) * c * tb],
                    (tb, 1),
                    par,
                );
            }
            for (oi, b) in bias.iter().enumerate() {
                let plane = &mut out_n[oi * hw..(oi + 1) * hw];
                for ty in ty0..ty1 {
                    let t0 = (ty - ty0) * tiles_x;
                    let products: [&[f32]; XI] = std::array::from_fn(|xi| {
                        &m[(xi * o + oi) * tb + t0..(xi * o + oi) * tb + t0 + tiles_x]
                    });
                    let (y0, y1) = (2 * ty, 2 * ty + 1);
                    let (top, bottom) = plane[y0 * w..].split_at_mut(w);
                    let bottom = (y1 < h).then(|| &mut bottom[..w]);
                    inverse_transform_row(products, *b, relu, inverse, [Some(top), bottom]);
                }
            }
        }
    });
}

/// `relu(conv3x3(x, weight) + bias)` (or without the ReLU) by Winograd F(2x2, 3x3).
struct WinogradConv3x3 {
    relu: bool,
}

impl CustomOp3 for WinogradConv3x3 {
    fn name(&self) -> &'static str {
        "winograd_conv3x3"
    }

    fn cpu_fwd(
        &self,
        xs: &CpuStorage,
        xl: &Layout,
        ws: &CpuStorage,
        wl: &Layout,
        bs: &CpuStorage,
        bl: &Layout,
    ) -> Result<(CpuStorage, Shape)> {
        let _timer =
            super::op_profile::OpTimer::start(|| super::op_profile::label(self.name(), xl.dims()));
        let (n, g) = dims_checked_3x3(xl, wl, self.name())?;
        let (x, weight, bias) = (
            contiguous_f32(xs, xl, self.name())?,
            contiguous_f32(ws, wl, self.name())?,
            contiguous_f32(bs, bl, self.name())?,
        );
        if bias.len() != g.o {
            candle_core::bail!(
                "winograd_conv3x3: bias has {} values for {} channels",
                bias.len(),
                g.o
            )
        }
        let u = transform_filters(weight, g.o, g.c);
        let par = Geometry::parallelism(n);
        let hw = g.h * g.w;
        let mut out = vec![0f32; n * g.o * hw];
        out.par_chunks_mut(g.o * hw)
            .zip(x.par_chunks(g.c * hw))
            .for_each(|(out_n, x_n)| convolve_image(x_n, &u, bias, g, self.relu, par, out_n));
        Ok((CpuStorage::F32(out), Shape::from((n, g.o, g.h, g.w))))
    }
}

/// 3x3 convolution with padding 1 and stride 1 (PyTorch semantics) by Winograd F(2x2, 3x3): `x` is
/// `N x C x H x W`, `weight` `O x C x 3 x 3`, `bias` `O`. No gradient (inference only).
pub fn winograd_conv3x3(x: &Tensor, weight: &Tensor, bias: &Tensor) -> Result<Tensor> {
    x.contiguous()?.apply_op3_no_bwd(
        &weight.contiguous()?,
        &bias.contiguous()?,
        &WinogradConv3x3 { relu: false },
    )
}

/// `relu(winograd_conv3x3(x, weight, bias))` in one op.
pub fn winograd_conv3x3_relu(x: &Tensor, weight: &Tensor, bias: &Tensor) -> Result<Tensor> {
    x.contiguous()?.apply_op3_no_bwd(
        &weight.contiguous()?,
        &bias.contiguous()?,
        &WinogradConv3x3 { relu: true },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One channel, one filter, by hand: every output of a 5 x 6 image (odd height: a half tile at
    /// the bottom) is the zero-padded 3x3 correlation.
    #[test]
    fn one_channel_equals_the_direct_sum() {
        let (h, w) = (5, 6);
        let x: Vec<f32> = (0..h * w).map(|i| (i as f32 * 0.37).sin()).collect();
        let g = [1.0, -2.0, 0.5, 3.0, 0.0, -1.0, 2.0, 1.5, -0.5];
        let geometry = Geometry { c: 1, o: 1, h, w };
        let mut out = vec![0f32; h * w];
        let u = transform_filters(&g, 1, 1);
        convolve_image(
            &x,
            &u,
            &[0.25],
            geometry,
            false,
            Parallelism::None,
            &mut out,
        );
        for y in 0..h {
            for xx in 0..w {
                let mut direct = 0.25;
                for ky in 0..3 {
                    for kx in 0..3 {
                        let (sy, sx) =
                            (y as isize + ky as isize - 1, xx as isize + kx as isize - 1);
                        if sy >= 0 && sy < h as isize && sx >= 0 && sx < w as isize {
                            direct += x[sy as usize * w + sx as usize] * g[ky * 3 + kx];
                        }
                    }
                }
                let value = out[y * w + xx];
                assert!(
                    (value - direct).abs() < 1e-5,
                    "({y},{xx}): {value} vs {direct}"
                );
            }
        }
    }
}
