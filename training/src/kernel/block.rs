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
/// the parameters in layout order, then the residual. The fill is compiled for the
/// input counts of the feature maps (8 and 5), so that a sample's row is a few vector
/// stores; any other count takes the general loop. Both give the same bits.
#[inline(always)]
pub(crate) fn normal_equations_chunk<V: Lanes>(
    net: &Network,
    p: &[f64],
    columns: &[&[f64]],
    target: &[f64],
    plan: &Plan,
) -> ChunkSums {
    match columns.len() {
        8 => normal_equations_fixed::<V, 8>(net, p, columns, target, plan),
        5 => normal_equations_fixed::<V, 5>(net, p, columns, target, plan),
        _ => normal_equations_general::<V>(net, p, columns, target, plan),
    }
}

/// [`normal_equations_chunk`] for `D` inputs. Per block: the hidden layer's `a = W2 f'(z)`
/// and `h` for every neuron and the residuals by vectorized loops over the samples, then
/// one pass over `G`'s rows that writes each sample's row (its inputs gathered once into
/// registers), then the sequential sum of squares, then `C += G'G`.
#[inline(always)]
fn normal_equations_fixed<V: Lanes, const D: usize>(
    net: &Network,
    p: &[f64],
    columns: &[&[f64]],
    target: &[f64],
    plan: &Plan,
) -> ChunkSums {
    let l = net.layout();
    let (np, s, nh) = (l.len(), plan.stride, l.hidden);
    assert!(l.inputs == D && columns.len() == D && np < s);
    let mut g = vec![0.0; BLOCK * s];
    for row in g.chunks_exact_mut(s) {
        row[l.b2()] = 1.0;
    }
    let mut c = vec![0.0; s * s];
    let mut sse = 0.0;
    let mut ah = vec![0.0; 2 * nh * BLOCK];
    let (mut z, mut out, mut r) = ([0.0; BLOCK], [0.0; BLOCK], [0.0; BLOCK]);
    for start in (0..target.len()).step_by(BLOCK) {
        let len = BLOCK.min(target.len() - start);
        let x: [&[f64]; D] = std::array::from_fn(|i| &columns[i][start..start + len]);
        out[..len].fill(p[l.b2()]);
        for (j, ah) in ah.chunks_exact_mut(2 * BLOCK).enumerate() {
            preactivation(p, &l, j, columns, start, &mut z[..len]);
            let w2 = p[l.w2(j)];
            let (a, h) = ah.split_at_mut(BLOCK);
            for t in 0..len {
                let (ht, dh) = act(net.activation, z[t]);
                out[t] += w2 * ht;
                a[t] = w2 * dh;
                h[t] = ht;
            }
        }
        if l.linear {
            for (i, col) in x.iter().enumerate() {
                let w = p[l.wp(i)];
                for (o, &x) in out[..len].iter_mut().zip(*col) {
                    *o += w * x;
                }
            }
        }
        for ((r, &o), &y) in r[..len].iter_mut().zip(&out[..len]).zip(&target[start..]) {
            *r = o - y;
        }
        let wp = l.wp(0);
        for (t, row) in g.chunks_exact_mut(s).take(len).enumerate() {
            let xt: [f64; D] = std::array::from_fn(|i| x[i][t]);
            // d out / d W1[j, i] = a x_i, d out / d b1[j] = a, d out / d W2[j] = h.
            for (j, ah) in ah.chunks_exact(2 * BLOCK).enumerate() {
                let (at, ht) = (ah[t], ah[BLOCK + t]);
                let w1 = l.w1(j, 0);
                for (gi, &xi) in row[w1..w1 + D].iter_mut().zip(&xt) {
                    *gi = at * xi;
                }
                row[l.b1(j)] = at;
                row[l.w2(j)] = ht;
            }
            if l.linear {
                row[wp..wp + D].copy_from_slice(&xt);
            }
            row[np] = r[t];
        }
        // The sequential sum, alone in its loop so that it stays in a register.
        let mut block_sse = sse;
        for &r in &r[..len] {
            block_sse += r * r;
        }
        sse = block_sse;
        plan.update::<V>(&g, len, &mut c);
    }
    ChunkSums { c, sse }
}

/// [`normal_equations_chunk`] for any number of inputs.
#[inline(always)]
fn normal_equations_general<V: Lanes>(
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

/// The orthogonal penalty's projections of one chunk ([`super::projections`]): `e_c =
/// sum_t q_c[t] f[t]` of the network part `f = out - b2 - Wp x` and, with `jacobian`,
/// `j[c * h + k] = sum_t q_c[t] g_k[t]` over the hidden indices `k < h` (`W1`, `b1`,
/// `W2`). Each sum is one chain `acc + q * v` (unfused) over the samples in order, and
/// `f` and `g` are computed with the operations of `Network::output_and_gradient`, so
/// the bits are those of the per-sample loop this replaces.
#[inline(always)]
pub(crate) fn projection_chunk(
    net: &Network,
    p: &[f64],
    columns: &[&[f64]],
    q: &[&[f64]],
    jacobian: bool,
) -> (Vec<f64>, Vec<f64>) {
    let l = net.layout();
    let (d, rank, n) = (l.inputs, q.len(), q.first().map_or(0, |c| c.len()));
    let h = l.wp(0).min(l.len());
    let hs = h.div_ceil(8) * 8;
    let mut e = vec![0.0; rank];
    let mut j = vec![0.0; if jacobian { rank * hs } else { 0 }];
    let mut g = vec![0.0; if jacobian { BLOCK * hs } else { 0 }];
    let mut xt = vec![0.0; BLOCK * d];
    let (mut z, mut out, mut f) = ([0.0; BLOCK], [0.0; BLOCK], [0.0; BLOCK]);
    // The start of `Iterator::sum` over f64, as the per-sample code sums the linear part.
    let zero: f64 = std::iter::empty::<f64>().sum();
    for start in (0..n).step_by(BLOCK) {
        let len = BLOCK.min(n - start);
        if jacobian {
            for (i, col) in columns.iter().enumerate() {
                for (xt, &x) in xt.chunks_exact_mut(d).zip(&col[start..start + len]) {
                    xt[i] = x;
                }
            }
        }
        out[..len].fill(p[l.b2()]);
        for jj in 0..l.hidden {
            preactivation(p, &l, jj, columns, start, &mut z[..len]);
            let w2 = p[l.w2(jj)];
            if jacobian {
                let (w1, b1, w2i) = (l.w1(jj, 0), l.b1(jj), l.w2(jj));
                for (t, row) in g.chunks_exact_mut(hs).take(len).enumerate() {
                    let (ht, dh) = act(net.activation, z[t]);
                    out[t] += w2 * ht;
                    let at = w2 * dh;
                    for (gi, &x) in row[w1..w1 + d].iter_mut().zip(&xt[t * d..(t + 1) * d]) {
                        *gi = at * x;
                    }
                    row[b1] = at;
                    row[w2i] = ht;
                }
            } else {
                for (o, &zt) in out[..len].iter_mut().zip(&z[..len]) {
                    *o += w2 * act(net.activation, zt).0;
                }
            }
        }
        if l.linear {
            for (i, col) in columns.iter().enumerate() {
                let w = p[l.wp(i)];
                for (o, &x) in out[..len].iter_mut().zip(&col[start..start + len]) {
                    *o += w * x;
                }
            }
            f[..len].fill(zero);
            for (i, col) in columns.iter().enumerate() {
                let w = p[l.wp(i)];
                for (s, &x) in f[..len].iter_mut().zip(&col[start..start + len]) {
                    *s += w * x;
                }
            }
        } else {
            f[..len].fill(zero);
        }
        let b2 = p[l.b2()];
        for t in 0..len {
            f[t] = out[t] - b2 - f[t];
        }
        for (c, qc) in q.iter().enumerate() {
            let qc = &qc[start..start + len];
            let mut acc = e[c];
            for (&qt, &ft) in qc.iter().zip(&f[..len]) {
                acc += qt * ft;
            }
            e[c] = acc;
        }
        if jacobian {
            for (t, row) in g.chunks_exact(hs).take(len).enumerate() {
                for (c, qc) in q.iter().enumerate() {
                    let qt = qc[start + t];
                    for (a, &v) in j[c * hs..c * hs + hs].iter_mut().zip(row) {
                        *a += qt * v;
                    }
                }
            }
        }
    }
    if jacobian {
        // Rows of h values, without the padding.
        let mut packed = Vec::with_capacity(rank * h);
        for c in 0..rank {
            packed.extend_from_slice(&j[c * hs..c * hs + h]);
        }
        j = packed;
    }
    (e, j)
}

#[cfg(test)]
mod tests {
    use super::super::syrk::{PORTABLE_TILE, Portable};
    use super::*;
    use pgnn_network::{Kind, MinMax};

    /// The fill for a fixed input count gives the bits of the general one, for each kind,
    /// activation and a partial block.
    #[test]
    fn the_fixed_fills_give_the_bits_of_the_general_one() {
        let n = 3 * BLOCK + 37;
        for kind in [Kind::Pgnn2, Kind::Pgnn1, Kind::Nnarx] {
            for (activation, hidden) in [(Activation::Tanh, 2), (Activation::Relu, 4)] {
                let l = kind.layout(hidden);
                let columns: Vec<Vec<f64>> = (0..l.inputs)
                    .map(|i| {
                        (0..n)
                            .map(|t| ((t * (i + 3)) as f64 * 0.01 + i as f64).sin())
                            .collect()
                    })
                    .collect();
                let target: Vec<f64> = (0..n).map(|t| (t as f64 * 0.007).cos()).collect();
                let unit = |d: usize| MinMax {
                    min: vec![-1.0; d],
                    max: vec![1.0; d],
                };
                let net = Network {
                    kind,
                    activation,
                    hidden,
                    input_norm: unit(l.inputs),
                    output_norm: unit(1),
                    ts: 1e-3,
                    params: (0..l.len()).map(|k| (k as f64 * 0.37).sin()).collect(),
                };
                let cols: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
                let np = l.len();
                let plan = Plan::new(np + 1, np, np, np, PORTABLE_TILE);
                let p = &net.params;
                let general = normal_equations_general::<Portable>(&net, p, &cols, &target, &plan);
                let fixed = normal_equations_chunk::<Portable>(&net, p, &cols, &target, &plan);
                let bits = |c: &ChunkSums| {
                    c.c.iter()
                        .chain([&c.sse])
                        .map(|x| x.to_bits())
                        .collect::<Vec<_>>()
                };
                assert_eq!(bits(&general), bits(&fixed), "{kind:?} {activation:?}");
            }
        }
    }
}
