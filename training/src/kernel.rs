//! Block kernels over the training data: the network's output, residuals and Jacobian for
//! a block of samples at a time, stored by column, and the symmetric rank-`B` update of
//! `J'J`. Never forms `J` (110,000 x 49 doubles); everything of a block stays in L1/L2.
//!
//! Runtime dispatch: on x86-64 with AVX2 and FMA the same generic code is compiled with
//! those features; elsewhere plainly. `J'J` and `J'r` come from one GEMM per block
//! (matrixmultiply, which dispatches its own AVX2/FMA kernels).
//! Results are deterministic on a given machine and thread count independent.

use pgnn_network::{Activation, Network, relu, tanh};
use rayon::prelude::*;

/// Samples per block.
pub const BLOCK: usize = 128;

/// Accumulated `J'J` (upper triangle, row-major `P x P`), `J'r`, `r'r`.
#[derive(Debug, Clone, PartialEq)]
pub struct Sums {
    /// Parameters `P`.
    pub p: usize,
    /// `J'J`, upper triangle filled.
    pub jtj: Vec<f64>,
    /// `J'r`.
    pub jtr: Vec<f64>,
    /// `r'r`.
    pub sse: f64,
}

/// Samples per parallel chunk. The chunking is fixed, and chunk results are added in
/// chunk order, so sums are bit-identical on any number of threads.
pub const CHUNK: usize = 8192;

fn chunk_columns(columns: &[Vec<f64>], range: std::ops::Range<usize>) -> Vec<&[f64]> {
    columns.iter().map(|c| &c[range.clone()]).collect()
}

fn chunks(n: usize) -> Vec<std::ops::Range<usize>> {
    (0..n)
        .step_by(CHUNK)
        .map(|s| s..(s + CHUNK).min(n))
        .collect()
}

/// Sum of squared residuals `out - target` over all samples (chunks in parallel).
pub fn sum_of_squares(net: &Network, params: &[f64], columns: &[Vec<f64>], target: &[f64]) -> f64 {
    let parts: Vec<f64> = chunks(target.len())
        .into_par_iter()
        .map(|r| sum_of_squares_serial(net, params, &chunk_columns(columns, r.clone()), &target[r]))
        .collect();
    parts.iter().sum()
}

/// `J'J`, `J'r`, `r'r` of residuals `out - target` over all samples (chunks in parallel).
pub fn normal_equations(
    net: &Network,
    params: &[f64],
    columns: &[Vec<f64>],
    target: &[f64],
) -> Sums {
    let parts: Vec<Sums> = chunks(target.len())
        .into_par_iter()
        .map(|r| {
            normal_equations_serial(net, params, &chunk_columns(columns, r.clone()), &target[r])
        })
        .collect();
    let np = net.layout().len();
    let mut total = Sums {
        p: np,
        jtj: vec![0.0; np * np],
        jtr: vec![0.0; np],
        sse: 0.0,
    };
    for part in parts {
        total.sse += part.sse;
        total
            .jtr
            .iter_mut()
            .zip(&part.jtr)
            .for_each(|(a, b)| *a += b);
        total
            .jtj
            .iter_mut()
            .zip(&part.jtj)
            .for_each(|(a, b)| *a += b);
    }
    total
}

fn sum_of_squares_serial(net: &Network, params: &[f64], columns: &[&[f64]], target: &[f64]) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU supports the features the function is compiled for.
        return unsafe { sse_avx2(net, params, columns, target) };
    }
    sse_generic(net, params, columns, target)
}

fn normal_equations_serial(
    net: &Network,
    params: &[f64],
    columns: &[&[f64]],
    target: &[f64],
) -> Sums {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU supports the features the function is compiled for.
        return unsafe { ne_avx2(net, params, columns, target) };
    }
    ne_generic(net, params, columns, target)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn sse_avx2(net: &Network, params: &[f64], columns: &[&[f64]], target: &[f64]) -> f64 {
    sse_generic(net, params, columns, target)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn ne_avx2(net: &Network, params: &[f64], columns: &[&[f64]], target: &[f64]) -> Sums {
    ne_generic(net, params, columns, target)
}

#[inline(always)]
fn act(a: Activation, z: f64) -> (f64, f64) {
    match a {
        Activation::Relu => relu(z),
        Activation::Tanh => {
            let t = tanh(z);
            (t, 1.0 - t * t)
        }
    }
}

/// Network output over one block, by column.
#[inline(always)]
fn block_output(
    net: &Network,
    p: &[f64],
    columns: &[&[f64]],
    start: usize,
    len: usize,
    out: &mut [f64; BLOCK],
) {
    let l = net.layout();
    out[..len].fill(p[l.b2()]);
    let mut z = [0.0; BLOCK];
    for j in 0..l.hidden {
        z[..len].fill(p[l.b1(j)]);
        for (i, col) in columns.iter().enumerate() {
            let w = p[l.w1(j, i)];
            for (zt, &x) in z[..len].iter_mut().zip(&col[start..start + len]) {
                *zt += w * x;
            }
        }
        let w2 = p[l.w2(j)];
        for (o, &zt) in out[..len].iter_mut().zip(&z[..len]) {
            *o += w2 * act(net.activation, zt).0;
        }
    }
    if l.linear {
        for (i, col) in columns.iter().enumerate() {
            let w = p[l.wp(i)];
            for (o, &x) in out[..len].iter_mut().zip(&col[start..start + len]) {
                *o += w * x;
            }
        }
    }
}

#[inline(always)]
fn sse_generic(net: &Network, p: &[f64], columns: &[&[f64]], target: &[f64]) -> f64 {
    let mut out = [0.0; BLOCK];
    let mut sse = 0.0;
    for start in (0..target.len()).step_by(BLOCK) {
        let len = BLOCK.min(target.len() - start);
        block_output(net, p, columns, start, len, &mut out);
        for (o, &y) in out[..len].iter().zip(&target[start..start + len]) {
            let r = o - y;
            sse += r * r;
        }
    }
    sse
}

#[inline(always)]
fn ne_generic(net: &Network, p: &[f64], columns: &[&[f64]], target: &[f64]) -> Sums {
    let l = net.layout();
    let np = l.len();
    let mut sse = 0.0;
    // Jacobian of one block by column: g[k * BLOCK + t] = d out_t / d p_k, so that every
    // loop below runs over contiguous samples and vectorizes; column np holds the
    // residuals, so that one GEMM gives [J'J | J'r].
    let mut g = vec![0.0; (np + 1) * BLOCK];
    let mut ext = vec![0.0; np * (np + 1)];
    let mut z = [0.0; BLOCK];
    let mut out = [0.0; BLOCK];
    let mut r = [0.0; BLOCK];
    for start in (0..target.len()).step_by(BLOCK) {
        let len = BLOCK.min(target.len() - start);
        out[..len].fill(p[l.b2()]);
        for j in 0..l.hidden {
            z[..len].fill(p[l.b1(j)]);
            for (i, col) in columns.iter().enumerate() {
                let w = p[l.w1(j, i)];
                for (zt, &x) in z[..len].iter_mut().zip(&col[start..start + len]) {
                    *zt += w * x;
                }
            }
            let w2 = p[l.w2(j)];
            let (head, tail) = g.split_at_mut(l.w2(j) * BLOCK);
            let (w1_part, b1_part) = head.split_at_mut(l.b1(0) * BLOCK);
            let gb1 = &mut b1_part[(l.b1(j) - l.b1(0)) * BLOCK..][..len];
            let gw2 = &mut tail[..len];
            for t in 0..len {
                let (h, dh) = act(net.activation, z[t]);
                out[t] += w2 * h;
                gb1[t] = w2 * dh;
                gw2[t] = h;
            }
            for (i, col) in columns.iter().enumerate() {
                let gw1 = &mut w1_part[l.w1(j, i) * BLOCK..][..len];
                for ((gt, &at), &x) in gw1.iter_mut().zip(gb1.iter()).zip(&col[start..start + len])
                {
                    *gt = at * x;
                }
            }
        }
        if l.linear {
            for (i, col) in columns.iter().enumerate() {
                let w = p[l.wp(i)];
                g[l.wp(i) * BLOCK..][..len].copy_from_slice(&col[start..start + len]);
                for (o, &x) in out[..len].iter_mut().zip(&col[start..start + len]) {
                    *o += w * x;
                }
            }
        }
        g[l.b2() * BLOCK..][..len].fill(1.0);
        for t in 0..len {
            r[t] = out[t] - target[start + t];
            sse += r[t] * r[t];
        }
        g[np * BLOCK..][..len].copy_from_slice(&r[..len]);
        // [J'J | J'r] += G' [G r] by a GEMM micro-kernel (matrixmultiply dispatches to
        // AVX2/FMA). SAFETY: the strides describe `g` (np + 1 columns of BLOCK samples,
        // `len` used) and `ext` (np x (np + 1), row-major); both buffers are that large.
        unsafe {
            matrixmultiply::dgemm(
                np,
                len,
                np + 1,
                1.0,
                g.as_ptr(),
                BLOCK as isize,
                1,
                g.as_ptr(),
                1,
                BLOCK as isize,
                1.0,
                ext.as_mut_ptr(),
                (np + 1) as isize,
                1,
            );
        }
    }
    let mut sums = Sums {
        p: np,
        jtj: vec![0.0; np * np],
        jtr: vec![0.0; np],
        sse,
    };
    for a in 0..np {
        sums.jtj[a * np..(a + 1) * np].copy_from_slice(&ext[a * (np + 1)..a * (np + 1) + np]);
        sums.jtr[a] = ext[a * (np + 1) + np];
    }
    sums
}
