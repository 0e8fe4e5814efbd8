//! One chunk of samples, block by block: the network's output and residuals, and for the
//! normal equations the Jacobian block (by sample, as [`syrk`](super::syrk) wants it)
//! filled in the same pass that computes the output, then `C += G'G` on it.
//!
//! The output's operations are those of [`Network::output_with`](pgnn_network::Network)
//! in the same order (the per-sample loops vectorize over samples, which does not
//! change any sample's arithmetic), so the bits do not depend on the block layout.

use pgnn_network::{Activation, Layout, Network, relu, tanh};

use super::BLOCK;
use super::syrk::{Lanes, Plan};

/// A chunk's `C` (by column, `stride x stride`) and `r'r`.
pub(crate) struct ChunkSums {
    pub c: Vec<f64>,
    pub sse: f64,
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
        preactivation(p, &l, j, columns, start, &mut z[..len]);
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

/// `r'r` of one chunk, summed over its samples in order.
#[inline(always)]
pub(crate) fn sse_chunk(net: &Network, p: &[f64], columns: &[&[f64]], target: &[f64]) -> f64 {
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

/// Hidden neuron `j`'s pre-activation `b1_j + sum_i w1_ji x_i` for the samples
/// `start..start + z.len()` of `columns`, summed in input order (the output pass and the
/// Jacobian pass share it, so both give the same bits).
#[inline(always)]
fn preactivation(p: &[f64], l: &Layout, j: usize, columns: &[&[f64]], start: usize, z: &mut [f64]) {
    let len = z.len();
    z.fill(p[l.b1(j)]);
    for (i, col) in columns.iter().enumerate() {
        let w = p[l.w1(j, i)];
        for (zt, &x) in z.iter_mut().zip(&col[start..start + len]) {
            *zt += w * x;
        }
    }
}

/// `[J'J | J'r]` (the entries `plan` covers) and `r'r` of one chunk. `G`'s columns are
/// the parameters in layout order, then the residual.
#[inline(always)]
pub(crate) fn normal_equations_chunk<V: Lanes>(
    net: &Network,
    p: &[f64],
    columns: &[&[f64]],
    target: &[f64],
    plan: &Plan,
) -> ChunkSums {
    let l = net.layout();
    let (np, d, s) = (l.len(), l.inputs, plan.stride);
    let mut g = vec![0.0; BLOCK * s];
    for row in g.chunks_exact_mut(s) {
        row[l.b2()] = 1.0;
    }
    let mut c = vec![0.0; s * s];
    let mut sse = 0.0;
    // The block's inputs by sample, for the rows of G.
    let mut xt = vec![0.0; BLOCK * d];
    let mut z = [0.0; BLOCK];
    let mut out = [0.0; BLOCK];
    let mut a = [0.0; BLOCK];
    let mut h = [0.0; BLOCK];
    for start in (0..target.len()).step_by(BLOCK) {
        let len = BLOCK.min(target.len() - start);
        for (i, col) in columns.iter().enumerate() {
            for (xt, &x) in xt.chunks_exact_mut(d).zip(&col[start..start + len]) {
                xt[i] = x;
            }
        }
        out[..len].fill(p[l.b2()]);
        for j in 0..l.hidden {
            preactivation(p, &l, j, columns, start, &mut z[..len]);
            let w2 = p[l.w2(j)];
            for t in 0..len {
                let (ht, dh) = act(net.activation, z[t]);
                out[t] += w2 * ht;
                a[t] = w2 * dh;
                h[t] = ht;
            }
            // d out / d W1[j, i] = a x_i, d out / d b1[j] = a, d out / d W2[j] = h.
            let w1 = l.w1(j, 0);
            for (t, row) in g.chunks_exact_mut(s).take(len).enumerate() {
                let at = a[t];
                for (gi, &x) in row[w1..w1 + d].iter_mut().zip(&xt[t * d..(t + 1) * d]) {
                    *gi = at * x;
                }
                row[l.b1(j)] = at;
                row[l.w2(j)] = h[t];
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
        let wp = l.wp(0);
        // A local of the loop, so that the (sequential) sum stays in a register.
        let mut block_sse = sse;
        for (t, (row, &y)) in g
            .chunks_exact_mut(s)
            .zip(&target[start..start + len])
            .enumerate()
        {
            let r = out[t] - y;
            block_sse += r * r;
            if l.linear {
                row[wp..wp + d].copy_from_slice(&xt[t * d..(t + 1) * d]);
            }
            row[np] = r;
        }
        sse = block_sse;
        plan.update::<V>(&g, len, &mut c);
    }
    ChunkSums { c, sse }
}

/// `C = X'X` of one chunk for `X = [x_1 .. x_d, 1]`: PGNN-II's physics columns and the
/// output bias, whose block of `J'J` does not depend on the weights.
#[inline(always)]
pub(crate) fn gram_chunk<V: Lanes>(columns: &[&[f64]], n: usize, plan: &Plan) -> ChunkSums {
    let (d, s) = (columns.len(), plan.stride);
    let mut g = vec![0.0; BLOCK * s];
    for row in g.chunks_exact_mut(s) {
        row[d] = 1.0;
    }
    let mut c = vec![0.0; s * s];
    for start in (0..n).step_by(BLOCK) {
        let len = BLOCK.min(n - start);
        for (i, col) in columns.iter().enumerate() {
            for (row, &x) in g.chunks_exact_mut(s).zip(&col[start..start + len]) {
                row[i] = x;
            }
        }
        plan.update::<V>(&g, len, &mut c);
    }
    ChunkSums { c, sse: 0.0 }
}
