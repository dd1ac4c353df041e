//! Winograd F(4x4, 3x3) convolution for inference: a 3x3 "same" convolution (bias and optional ReLU
//! fused) as 36 GEMMs over transformed 6x6 input tiles, 2.25 multiplies per output instead of 9.
//!
//! Lavin & Gray, "Fast Algorithms for Convolutional Neural Networks" (2016): `Y = Aᵀ[(G g Gᵀ) ⊙
//! (Bᵀ d B)]A` for each 4x4 output tile `Y`, its 6x6 input patch `d` and the 3x3 filter `g`, with
//! the interpolation points 0, ±1, ±2. The result differs from the direct sum by rounding (about
//! 1e-6 relative on the MiniUNet's layers). The transforms run on whole rows of tiles at a time
//! (plain loops the compiler vectorises). Backward: [`super::fast_conv`]'s im2col gradients. (The
//! input gradient is itself a 3x3 convolution and could run here, but its rounding moved a
//! weight gradient 1.0e-5 relative from PyTorch's, past the tolerance of the equality test.)

use candle_core::{CpuStorage, CustomOp3, Layout, Result, Shape, Tensor};
use gemm::Parallelism;
use rayon::prelude::*;

use super::fast_conv::{
    Conv3x3Operands, Geometry, batch_parallelism, conv3x3_gradients, conv3x3_operands, gemm_f32,
    with_scratch,
};

/// Outputs per tile side.
const M: usize = 4;
/// Inputs per tile side (`M + 2`).
const ALPHA: usize = 6;
/// Positions in a transformed tile (6 x 6).
const XI: usize = ALPHA * ALPHA;

/// Output tiles per block: the transformed inputs and products of one block (`36 x C x tiles` and
/// `36 x O x tiles` floats) stay in the caches, and each GEMM is still wide enough to be efficient.
const BLOCK_TILES: usize = 128;

/// `G (g0, g1, g2)`: the filter at the 6 points.
fn filter_points(g0: f32, g1: f32, g2: f32) -> [f32; ALPHA] {
    [
        g0 / 4.0,
        -(g0 + g1 + g2) / 6.0,
        -(g0 - g1 + g2) / 6.0,
        g0 / 24.0 + g1 / 12.0 + g2 / 6.0,
        g0 / 24.0 - g1 / 12.0 + g2 / 6.0,
        g2,
    ]
}

/// `U = G g Gᵀ` for every filter: `36 x O x C`, position-major (`u[(xi * O + o) * C + c]`).
fn transform_filters(weight: &[f32], o: usize, c: usize) -> Vec<f32> {
    let mut u = vec![0f32; XI * o * c];
    for oi in 0..o {
        for ci in 0..c {
            let g = &weight[(oi * c + ci) * 9..(oi * c + ci + 1) * 9];
            // G g: 6 x 3, one filter column at a time.
            let columns: [[f32; ALPHA]; 3] =
                std::array::from_fn(|j| filter_points(g[j], g[3 + j], g[6 + j]));
            // (G g) Gᵀ: 6 x 6.
            for i in 0..ALPHA {
                let row = filter_points(columns[0][i], columns[1][i], columns[2][i]);
                for (j, value) in row.into_iter().enumerate() {
                    u[((i * ALPHA + j) * o + oi) * c + ci] = value;
                }
            }
        }
    }
    u
}

/// `out_j[t] = (Bᵀ d)_j` for `t < n`, `d_q = d[q][t]`.
fn input_transform(d: [&[f32]; ALPHA], out: [&mut [f32]; ALPHA], n: usize) {
    let [d0, d1, d2, d3, d4, d5] = d;
    let [v0, v1, v2, v3, v4, v5] = out;
    let (d0, d1, d2, d3, d4, d5) = (&d0[..n], &d1[..n], &d2[..n], &d3[..n], &d4[..n], &d5[..n]);
    let (v0, v1, v2, v3, v4, v5) = (
        &mut v0[..n],
        &mut v1[..n],
        &mut v2[..n],
        &mut v3[..n],
        &mut v4[..n],
        &mut v5[..n],
    );
    for t in 0..n {
        let (a, b, c, d, e, f) = (d0[t], d1[t], d2[t], d3[t], d4[t], d5[t]);
        v0[t] = 4.0 * a - 5.0 * c + e;
        v1[t] = -4.0 * (b + c) + d + e;
        v2[t] = 4.0 * (b - c) - d + e;
        v3[t] = 2.0 * (d - b) - c + e;
        v4[t] = 2.0 * (b - d) - c + e;
        v5[t] = 4.0 * b - 5.0 * d + f;
    }
}

/// `out_r[t] = (Aᵀ m)_r` for `t < n`, `m_q = m[q][t]`.
fn output_transform(m: [&[f32]; ALPHA], out: [&mut [f32]; M], n: usize) {
    let [m0, m1, m2, m3, m4, m5] = m;
    let [y0, y1, y2, y3] = out;
    let (m0, m1, m2, m3, m4, m5) = (&m0[..n], &m1[..n], &m2[..n], &m3[..n], &m4[..n], &m5[..n]);
    let (y0, y1, y2, y3) = (&mut y0[..n], &mut y1[..n], &mut y2[..n], &mut y3[..n]);
    for t in 0..n {
        let (sum12, diff12) = (m1[t] + m2[t], m1[t] - m2[t]);
        let (sum34, diff34) = (m3[t] + m4[t], m3[t] - m4[t]);
        y0[t] = m0[t] + sum12 + sum34;
        y1[t] = diff12 + 2.0 * diff34;
        y2[t] = sum12 + 4.0 * sum34;
        y3[t] = diff12 + 8.0 * diff34 + m5[t];
    }
}

/// `N` disjoint `len`-long slices of `data` at `starts`, each at least `len` past the one before.
fn disjoint_rows<const N: usize>(
    data: &mut [f32],
    starts: [usize; N],
    len: usize,
) -> [&mut [f32]; N] {
    let mut rest = data;
    let mut consumed = 0;
    std::array::from_fn(|i| {
        let (_, tail) = std::mem::take(&mut rest).split_at_mut(starts[i] - consumed);
        let (row, after) = tail.split_at_mut(len);
        consumed = starts[i] + len;
        rest = after;
        row
    })
}

/// `N` consecutive `len`-long slices of `data`.
fn split_rows<const N: usize>(data: &mut [f32], len: usize) -> [&mut [f32]; N] {
    let mut chunks = data.chunks_mut(len);
    std::array::from_fn(|_| chunks.next().expect("scratch holds N rows"))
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
    let (tiles_y, tiles_x) = (h.div_ceil(M), w.div_ceil(M));
    let rows_per_block = (BLOCK_TILES / tiles_x).clamp(1, tiles_y);
    let block_max = rows_per_block * tiles_x;
    // Row scratch: a padded input row and its 4 phases (tiles_x + 1 each), the horizontal transforms
    // of the block's input rows (6 x tiles_x per row), the inverse's 24 + 4 rows.
    let phase_len = tiles_x + 1;
    let block_rows = M * rows_per_block + 2;
    let row_scratch = M * (phase_len + 1)
        + M * phase_len
        + block_rows * ALPHA * tiles_x
        + (M * ALPHA + M) * tiles_x;
    with_scratch(XI * (c + o) * block_max + row_scratch, |scratch| {
        let (v_all, rest) = scratch.split_at_mut(XI * c * block_max);
        let (m_all, rest) = rest.split_at_mut(XI * o * block_max);
        let (padded, rest) = rest.split_at_mut(M * (phase_len + 1));
        let (phases, rest) = rest.split_at_mut(M * phase_len);
        let (hrows, rest) = rest.split_at_mut(block_rows * ALPHA * tiles_x);
        let (vertical, horizontal) = rest.split_at_mut(M * ALPHA * tiles_x);
        padded.fill(0.0);
        for ty0 in (0..tiles_y).step_by(rows_per_block) {
            let ty1 = (ty0 + rows_per_block).min(tiles_y);
            let tb = (ty1 - ty0) * tiles_x;
            let v = &mut v_all[..XI * c * tb];
            let m = &mut m_all[..XI * o * tb];
            for ci in 0..c {
                let plane = &x_n[ci * hw..(ci + 1) * hw];
                // Horizontal transforms of the block's input rows (M ty0 - 1 ..= M ty1), each once
                // (neighbouring tile rows share two): hrows[lr * 6 + j] holds element j of local
                // row lr, tile by tile.
                for lr in 0..M * (ty1 - ty0) + 2 {
                    let y = (M * ty0 + lr) as isize - 1;
                    let out: [&mut [f32]; ALPHA] =
                        split_rows(&mut hrows[lr * ALPHA * tiles_x..], tiles_x);
                    if y < 0 || y >= h as isize {
                        out.into_iter().for_each(|row| row.fill(0.0));
                        continue;
                    }
                    // Padded row p = [0, line..., 0...]: phase k holds p[4 t + k].
                    padded[1..=w].copy_from_slice(&plane[y as usize * w..(y as usize + 1) * w]);
                    for (k, phase) in phases.chunks_mut(phase_len).enumerate() {
                        for (t, value) in phase.iter_mut().enumerate() {
                            *value = padded[M * t + k];
                        }
                    }
                    let phase = |q: usize| {
                        let start = (q % M) * phase_len + q / M;
                        &phases[start..start + tiles_x]
                    };
                    input_transform(std::array::from_fn(phase), out, tiles_x);
                }
                // Vertical half: combine the 6 rows of each tile row, straight into each
                // position's slice of v.
                for lt in 0..ty1 - ty0 {
                    let t0 = lt * tiles_x;
                    for j in 0..ALPHA {
                        let rows: [&[f32]; ALPHA] = std::array::from_fn(|r| {
                            let start = ((M * lt + r) * ALPHA + j) * tiles_x;
                            &hrows[start..start + tiles_x]
                        });
                        let starts = std::array::from_fn(|i| ((i * ALPHA + j) * c + ci) * tb + t0);
                        input_transform(rows, disjoint_rows(v, starts, tiles_x), tiles_x);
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
                    let product = |xi: usize| {
                        let start = (xi * o + oi) * tb + t0;
                        &m[start..start + tiles_x]
                    };
                    // Aᵀ m: vertical[r * 6 + j] is row r of the output tile, column j of m.
                    for j in 0..ALPHA {
                        let starts: [usize; M] = std::array::from_fn(|r| (r * ALPHA + j) * tiles_x);
                        output_transform(
                            std::array::from_fn(|i| product(i * ALPHA + j)),
                            disjoint_rows(vertical, starts, tiles_x),
                            tiles_x,
                        );
                    }
                    // (Aᵀ m) A: each output row, its 4 phases interleaved into the image.
                    for r in 0..M {
                        let y = M * ty + r;
                        if y >= h {
                            break;
                        }
                        let cols: [&[f32]; ALPHA] = std::array::from_fn(|j| {
                            &vertical[(r * ALPHA + j) * tiles_x..(r * ALPHA + j + 1) * tiles_x]
                        });
                        let outs: [&mut [f32]; M] = split_rows(horizontal, tiles_x);
                        output_transform(cols, outs, tiles_x);
                        let out_row = &mut plane[y * w..(y + 1) * w];
                        for (x, value) in out_row.iter_mut().enumerate() {
                            let v = horizontal[(x % M) * tiles_x + x / M] + b;
                            *value = if relu { v.max(0.0) } else { v };
                        }
                    }
                }
            }
        }
    });
}

/// `relu(conv3x3(x, weight) + bias)` (or without the ReLU) by Winograd F(4x4, 3x3).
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
        let Conv3x3Operands {
            n,
            g,
            x,
            weight,
            bias,
        } = conv3x3_operands(self.name(), (xs, xl), (ws, wl), (bs, bl))?;
        let u = transform_filters(weight, g.o, g.c);
        let par = batch_parallelism(n);
        let hw = g.h * g.w;
        let mut out = vec![0f32; n * g.o * hw];
        out.par_chunks_mut(g.o * hw)
            .zip(x.par_chunks(g.c * hw))
            .for_each(|(out_n, x_n)| convolve_image(x_n, &u, bias, g, self.relu, par, out_n));
        Ok((CpuStorage::F32(out), Shape::from((n, g.o, g.h, g.w))))
    }

    fn bwd(
        &self,
        x: &Tensor,
        weight: &Tensor,
        _bias: &Tensor,
        res: &Tensor,
        grad_res: &Tensor,
    ) -> Result<(Option<Tensor>, Option<Tensor>, Option<Tensor>)> {
        conv3x3_gradients(
            x,
            weight,
            res,
            grad_res,
            self.relu,
            super::fast_conv::im2col_input_gradient,
        )
    }
}

/// 3x3 convolution with padding 1 and stride 1 (PyTorch semantics) by Winograd F(4x4, 3x3): `x` is
/// `N x C x H x W`, `weight` `O x C x 3 x 3`, `bias` `O`.
pub fn winograd_conv3x3(x: &Tensor, weight: &Tensor, bias: &Tensor) -> Result<Tensor> {
    x.contiguous()?.apply_op3(
        &weight.contiguous()?,
        &bias.contiguous()?,
        WinogradConv3x3 { relu: false },
    )
}

/// `relu(winograd_conv3x3(x, weight, bias))` in one op (the ReLU gradient reuses the op's output).
pub fn winograd_conv3x3_relu(x: &Tensor, weight: &Tensor, bias: &Tensor) -> Result<Tensor> {
    x.contiguous()?.apply_op3(
        &weight.contiguous()?,
        &bias.contiguous()?,
        WinogradConv3x3 { relu: true },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One channel, one filter, by hand: every output of a 7 x 10 image (partial tiles at the right
    /// and the bottom) is the zero-padded 3x3 correlation.
    #[test]
    fn one_channel_equals_the_direct_sum() {
        let (h, w) = (7, 10);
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
