//! Block kernels over the training data: the network's output, residuals and Jacobian for
//! a block of samples at a time, and the symmetric rank-`B` update of one triangle of
//! `J'J` (with `J'r`) on each block (`syrk`). Never forms `J` (110,000 x 49 doubles);
//! everything of a block stays in L1/L2.
//!
//! Runtime dispatch ([`crate::isa`]): on x86-64 with AVX-512 (or AVX2 and FMA) the same
//! generic code is compiled with those features and the matching micro-kernel and tile;
//! elsewhere plainly. `PGNN_ISA` forces one the CPU has.
//!
//! Results are bit-identical on any thread count and whether chunks run in parallel or
//! serially ([`Exec`]): samples are cut into fixed chunks of fixed blocks, every entry
//! is summed over a block's samples in sample order, blocks in order into their chunk,
//! chunks in order into the total. This is also the order of the `matrixmultiply` GEMM
//! the micro-kernels replaced, so trained networks kept their bits.

mod block;
mod syrk;

use pgnn_network::Network;
use rayon::prelude::*;

use crate::isa::{self, Isa};
use block::ChunkSums;
use syrk::{Plan, Portable};

/// Samples per block.
pub const BLOCK: usize = 128;

/// Samples per parallel chunk. The chunking is fixed, and chunk results are added in
/// chunk order, so sums are bit-identical on any number of threads.
pub const CHUNK: usize = 8192;

/// Accumulated `J'J` (row-major `P x P`, both triangles), `J'r`, `r'r`.
#[derive(Debug, Clone, PartialEq)]
pub struct Sums {
    /// Parameters `P`.
    pub p: usize,
    /// `J'J`, symmetric.
    pub jtj: Vec<f64>,
    /// `J'r`.
    pub jtr: Vec<f64>,
    /// `r'r`.
    pub sse: f64,
}

/// How the chunks of one pass over the data run. Both give the same bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exec {
    /// Chunks in parallel on the current rayon pool: one training on many cores.
    Parallel,
    /// Chunks one after the other on the calling thread: restarts that already fill
    /// every core, one each, without synchronising inside an epoch.
    Serial,
}

/// PGNN-II's block of `J'J` that does not depend on the weights: the physics layer's
/// columns are the inputs themselves and the output bias's column is ones
/// (`d out / d Wp_i = x_i`, `d out / d b2 = 1`). Computed once per training data set in
/// the kernel's own order, so that using it gives the same bits as recomputing it.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstantBlock {
    inputs: usize,
    samples: usize,
    /// `(d + 1) x (d + 1)`, row-major, both triangles.
    values: Vec<f64>,
}

impl ConstantBlock {
    /// The block of `[x_1 .. x_d, 1]' [x_1 .. x_d, 1]` over `columns`.
    pub fn new(columns: &[Vec<f64>], exec: Exec) -> Self {
        let d = columns.len();
        let n = columns.first().map_or(0, Vec::len);
        let isa = isa::current();
        let plan = Plan::new(d + 1, d + 1, d, d + 1, tile(isa));
        let s = plan.stride;
        let mut c = vec![0.0; s * s];
        fold_chunks(
            n,
            exec,
            |r| isa.gram_chunk(&chunk_columns(columns, r.clone()), r.len(), &plan),
            |part| add_to(&mut c, &part.c),
        );
        let m = d + 1;
        let mut values = vec![0.0; m * m];
        for a in 0..m {
            for b in a..m {
                values[a * m + b] = c[b * s + a];
                values[b * m + a] = c[b * s + a];
            }
        }
        Self {
            inputs: d,
            samples: n,
            values,
        }
    }
}

fn chunk_columns<C: AsRef<[f64]>>(columns: &[C], range: std::ops::Range<usize>) -> Vec<&[f64]> {
    columns.iter().map(|c| &c.as_ref()[range.clone()]).collect()
}

fn chunks(n: usize) -> Vec<std::ops::Range<usize>> {
    (0..n)
        .step_by(CHUNK)
        .map(|s| s..(s + CHUNK).min(n))
        .collect()
}

/// `add` applied to each chunk's `part`, in chunk order.
fn fold_chunks<T: Send>(
    n: usize,
    exec: Exec,
    part: impl Fn(std::ops::Range<usize>) -> T + Sync,
    add: impl FnMut(T),
) {
    match exec {
        Exec::Parallel => {
            let parts: Vec<T> = chunks(n).into_par_iter().map(&part).collect();
            parts.into_iter().for_each(add);
        }
        Exec::Serial => chunks(n).into_iter().map(part).for_each(add),
    }
}

fn add_to(total: &mut [f64], part: &[f64]) {
    total.iter_mut().zip(part).for_each(|(a, b)| *a += b);
}

/// Sum of squared residuals `out - target` over all samples (chunks in parallel).
pub fn sum_of_squares(net: &Network, params: &[f64], columns: &[Vec<f64>], target: &[f64]) -> f64 {
    sum_of_squares_with(net, params, columns, target, Exec::Parallel)
}

/// [`sum_of_squares`], chunks run as `exec` says.
pub fn sum_of_squares_with(
    net: &Network,
    params: &[f64],
    columns: &[Vec<f64>],
    target: &[f64],
    exec: Exec,
) -> f64 {
    let isa = isa::current();
    let mut sse = 0.0;
    fold_chunks(
        target.len(),
        exec,
        |r| isa.sse_chunk(net, params, &chunk_columns(columns, r.clone()), &target[r]),
        |part| sse += part,
    );
    sse
}

/// `J'J`, `J'r`, `r'r` of residuals `out - target` over all samples (chunks in parallel).
pub fn normal_equations(
    net: &Network,
    params: &[f64],
    columns: &[Vec<f64>],
    target: &[f64],
) -> Sums {
    normal_equations_with(net, params, columns, target, Exec::Parallel, None)
}

/// [`normal_equations`], chunks run as `exec` says; `constant` (of these `columns`)
/// spares PGNN-II's constant block. Panics if `constant` belongs to other data.
pub fn normal_equations_with(
    net: &Network,
    params: &[f64],
    columns: &[Vec<f64>],
    target: &[f64],
    exec: Exec,
    constant: Option<&ConstantBlock>,
) -> Sums {
    normal_equations_isa(isa::current(), net, params, columns, target, exec, constant)
}

fn normal_equations_isa(
    isa: Isa,
    net: &Network,
    params: &[f64],
    columns: &[Vec<f64>],
    target: &[f64],
    exec: Exec,
    constant: Option<&ConstantBlock>,
) -> Sums {
    assert!(isa.supported(), "this CPU cannot run the {isa} kernels");
    let l = net.layout();
    let np = l.len();
    let constant = constant.filter(|_| l.linear);
    if let Some(k) = constant {
        assert!(
            k.inputs == l.inputs && k.samples == target.len(),
            "the constant block of {} inputs and {} samples belongs to other data ({} inputs, {} samples)",
            k.inputs,
            k.samples,
            l.inputs,
            target.len()
        );
    }
    // Rows from `first_constant` on are PGNN-II's constant columns: only J'r is needed.
    let first_constant = if constant.is_some() { l.wp(0) } else { np };
    let plan = Plan::new(np + 1, np, np, first_constant, tile(isa));
    let s = plan.stride;
    let mut c = vec![0.0; s * s];
    let mut sse = 0.0;
    fold_chunks(
        target.len(),
        exec,
        |r| {
            let cols = chunk_columns(columns, r.clone());
            isa.normal_equations_chunk(net, params, &cols, &target[r], &plan)
        },
        |part| {
            sse += part.sse;
            add_to(&mut c, &part.c);
        },
    );
    let mut sums = Sums {
        p: np,
        jtj: vec![0.0; np * np],
        jtr: (0..np).map(|a| c[np * s + a]).collect(),
        sse,
    };
    let m = l.inputs + 1;
    for a in 0..np {
        for b in a..np {
            let v = match constant {
                Some(k) if a >= first_constant => {
                    k.values[(a - first_constant) * m + b - first_constant]
                }
                _ => c[b * s + a],
            };
            sums.jtj[a * np + b] = v;
            sums.jtj[b * np + a] = v;
        }
    }
    sums
}

/// The orthogonal penalty's projections ([`crate::orthogonal`]) over all samples: `e_c =
/// sum_t q_c[t] f(x_t)` of the network part `f = out - b2 - Wp x` (the output less its bias
/// and physics layer) and, with `jacobian`, `J[c * h + k] = sum_t q_c[t] df(x_t)/dp_k` over
/// the `h` hidden indices (`W1`, `b1`, `W2`: the parameters before the physics layer),
/// row-major `rank x h`. `q` holds the `rank` columns of `Q`, each as long as `columns`.
/// Chunks run in parallel; each sum runs over a chunk's samples in order, chunks in order.
pub fn projections(
    net: &Network,
    params: &[f64],
    columns: &[Vec<f64>],
    q: &[&[f64]],
    jacobian: bool,
) -> (Vec<f64>, Vec<f64>) {
    projections_isa(isa::current(), net, params, columns, q, jacobian)
}

pub(crate) fn projections_isa(
    isa: Isa,
    net: &Network,
    params: &[f64],
    columns: &[Vec<f64>],
    q: &[&[f64]],
    jacobian: bool,
) -> (Vec<f64>, Vec<f64>) {
    assert!(isa.supported(), "this CPU cannot run the {isa} kernels");
    let l = net.layout();
    let h = l.wp(0).min(l.len());
    let n = columns.first().map_or(0, Vec::len);
    assert!(
        q.iter().all(|c| c.len() == n),
        "Q's columns and the data differ in length"
    );
    let mut e = vec![0.0; q.len()];
    let mut j = vec![0.0; if jacobian { q.len() * h } else { 0 }];
    fold_chunks(
        n,
        Exec::Parallel,
        |r| {
            let cols = chunk_columns(columns, r.clone());
            let qs: Vec<&[f64]> = q.iter().map(|c| &c[r.clone()]).collect();
            isa.projection_chunk(net, params, &cols, &qs, jacobian)
        },
        |(pe, pj)| {
            add_to(&mut e, &pe);
            add_to(&mut j, &pj);
        },
    );
    (e, j)
}

/// `avx512 (J'J tile 16 x 8, 2 vectors of 8)`, say: the instruction set and its `J'J`
/// micro-kernel's register tile.
pub fn describe_tile(isa: Isa) -> String {
    let (lanes, vectors, cols) = tile(isa);
    format!(
        "{} (J'J tile {} x {cols}, {vectors} vector{} of {lanes})",
        isa.name(),
        lanes * vectors,
        if vectors == 1 { "" } else { "s" }
    )
}

/// The CPU, the instruction set in use with its tile, and why it is the one in use:
/// `AMD EPYC, avx2 (J'J tile 8 x 6, 2 vectors of 4) (forced by PGNN_ISA=avx2, best avx512)`.
pub fn describe() -> String {
    format!(
        "{}, {} ({})",
        isa::cpu(),
        describe_tile(isa::current()),
        isa::how_chosen()
    )
}

/// The register tile of `isa`'s `J'J` micro-kernel: (lanes per vector, row vectors,
/// columns).
pub fn tile(isa: Isa) -> (usize, usize, usize) {
    match isa {
        Isa::Avx512 => syrk::AVX512_TILE,
        Isa::Avx2 => syrk::AVX2_TILE,
        Isa::Scalar => syrk::PORTABLE_TILE,
    }
}

/// The kernels of each instruction set. Only [`isa`] hands out an `Isa` other than
/// `Scalar` for a CPU that has it, which makes the calls below sound.
trait Kernels {
    fn sse_chunk(self, net: &Network, p: &[f64], columns: &[&[f64]], target: &[f64]) -> f64;
    fn normal_equations_chunk(
        self,
        net: &Network,
        p: &[f64],
        columns: &[&[f64]],
        target: &[f64],
        plan: &Plan,
    ) -> ChunkSums;
    fn gram_chunk(self, columns: &[&[f64]], n: usize, plan: &Plan) -> ChunkSums;
    fn projection_chunk(
        self,
        net: &Network,
        p: &[f64],
        columns: &[&[f64]],
        q: &[&[f64]],
        jacobian: bool,
    ) -> (Vec<f64>, Vec<f64>);
}

impl Kernels for Isa {
    fn sse_chunk(self, net: &Network, p: &[f64], columns: &[&[f64]], target: &[f64]) -> f64 {
        match self {
            // SAFETY: `isa` hands out only instruction sets the CPU has (`supported`).
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => unsafe { x86::sse_avx512(net, p, columns, target) },
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => unsafe { x86::sse_avx2(net, p, columns, target) },
            _ => block::sse_chunk(net, p, columns, target),
        }
    }

    fn normal_equations_chunk(
        self,
        net: &Network,
        p: &[f64],
        columns: &[&[f64]],
        target: &[f64],
        plan: &Plan,
    ) -> ChunkSums {
        match self {
            // SAFETY: `isa` hands out only instruction sets the CPU has (`supported`).
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => unsafe { x86::ne_avx512(net, p, columns, target, plan) },
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => unsafe { x86::ne_avx2(net, p, columns, target, plan) },
            _ => block::normal_equations_chunk::<Portable>(net, p, columns, target, plan),
        }
    }

    fn gram_chunk(self, columns: &[&[f64]], n: usize, plan: &Plan) -> ChunkSums {
        match self {
            // SAFETY: `isa` hands out only instruction sets the CPU has (`supported`).
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => unsafe { x86::gram_avx512(columns, n, plan) },
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => unsafe { x86::gram_avx2(columns, n, plan) },
            _ => block::gram_chunk::<Portable>(columns, n, plan),
        }
    }

    fn projection_chunk(
        self,
        net: &Network,
        p: &[f64],
        columns: &[&[f64]],
        q: &[&[f64]],
        jacobian: bool,
    ) -> (Vec<f64>, Vec<f64>) {
        match self {
            // SAFETY: `isa` hands out only instruction sets the CPU has (`supported`).
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => unsafe { x86::proj_avx512(net, p, columns, q, jacobian) },
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => unsafe { x86::proj_avx2(net, p, columns, q, jacobian) },
            _ => block::projection_chunk(net, p, columns, q, jacobian),
        }
    }
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    //! The block code compiled for AVX-512 and for AVX2 + FMA.
    use super::block::{self, ChunkSums};
    use super::syrk::{Avx2, Avx512, Plan};
    use pgnn_network::Network;

    #[target_feature(enable = "avx512f,avx2,fma")]
    pub(super) unsafe fn sse_avx512(n: &Network, p: &[f64], x: &[&[f64]], y: &[f64]) -> f64 {
        block::sse_chunk(n, p, x, y)
    }

    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn sse_avx2(n: &Network, p: &[f64], x: &[&[f64]], y: &[f64]) -> f64 {
        block::sse_chunk(n, p, x, y)
    }

    #[target_feature(enable = "avx512f,avx2,fma")]
    pub(super) unsafe fn ne_avx512(
        n: &Network,
        p: &[f64],
        x: &[&[f64]],
        y: &[f64],
        plan: &Plan,
    ) -> ChunkSums {
        block::normal_equations_chunk::<Avx512>(n, p, x, y, plan)
    }

    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn ne_avx2(
        n: &Network,
        p: &[f64],
        x: &[&[f64]],
        y: &[f64],
        plan: &Plan,
    ) -> ChunkSums {
        block::normal_equations_chunk::<Avx2>(n, p, x, y, plan)
    }

    #[target_feature(enable = "avx512f,avx2,fma")]
    pub(super) unsafe fn gram_avx512(x: &[&[f64]], len: usize, plan: &Plan) -> ChunkSums {
        block::gram_chunk::<Avx512>(x, len, plan)
    }

    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn gram_avx2(x: &[&[f64]], len: usize, plan: &Plan) -> ChunkSums {
        block::gram_chunk::<Avx2>(x, len, plan)
    }

    /// Projections of one chunk: each element's operations are fixed (unfused), the
    /// features only widen the vectors.
    #[target_feature(enable = "avx512f,avx2,fma")]
    pub(super) unsafe fn proj_avx512(
        n: &Network,
        p: &[f64],
        x: &[&[f64]],
        q: &[&[f64]],
        jacobian: bool,
    ) -> (Vec<f64>, Vec<f64>) {
        block::projection_chunk(n, p, x, q, jacobian)
    }

    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn proj_avx2(
        n: &Network,
        p: &[f64],
        x: &[&[f64]],
        q: &[&[f64]],
        jacobian: bool,
    ) -> (Vec<f64>, Vec<f64>) {
        block::projection_chunk(n, p, x, q, jacobian)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pgnn_network::{Activation, Kind, MinMax};

    /// PGNN-II (n = 3) on synthetic data of two chunks and a partial block.
    fn problem(activation: Activation) -> (Network, Vec<Vec<f64>>, Vec<f64>) {
        let (kind, hidden, n) = (Kind::Pgnn2, 3, CHUNK + 1000 + 37);
        let l = kind.layout(hidden);
        let columns: Vec<Vec<f64>> = (0..l.inputs)
            .map(|i| {
                (0..n)
                    .map(|t| ((t * (i + 3)) as f64 * 0.001 + i as f64).sin())
                    .collect()
            })
            .collect();
        let target = (0..n).map(|t| (t as f64 * 0.0007).cos()).collect();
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
        (net, columns, target)
    }

    fn bits(s: &Sums) -> Vec<u64> {
        s.jtj
            .iter()
            .chain(&s.jtr)
            .chain([&s.sse])
            .map(|x| x.to_bits())
            .collect()
    }

    /// The portable kernels first, then the SIMD ones this CPU has.
    fn isas() -> Vec<Isa> {
        let mut v = Isa::available();
        v.rotate_right(1);
        v
    }

    #[test]
    fn serial_parallel_and_the_constant_block_give_the_same_bits() {
        for activation in [Activation::Tanh, Activation::Relu] {
            let (net, x, y) = problem(activation);
            let p = &net.params;
            let constant = ConstantBlock::new(&x, Exec::Serial);
            assert_eq!(constant, ConstantBlock::new(&x, Exec::Parallel));
            let fused: Vec<Isa> = isas().into_iter().filter(|&i| i != Isa::Scalar).collect();
            // The SIMD kernels agree with each other bit for bit; the portable one (no
            // FMA on x86-64) to rounding.
            let reference = normal_equations_isa(isas()[0], &net, p, &x, &y, Exec::Parallel, None);
            let mut want = None;
            for &isa in &fused {
                for exec in [Exec::Parallel, Exec::Serial] {
                    for k in [None, Some(&constant)] {
                        let s = normal_equations_isa(isa, &net, p, &x, &y, exec, k);
                        let b = bits(&s);
                        assert_eq!(*want.get_or_insert(b.clone()), b, "{isa:?} {exec:?}");
                    }
                }
            }
            let s = normal_equations_with(&net, p, &x, &y, Exec::Serial, Some(&constant));
            let scale = s.jtj.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            for (a, b) in s.jtj.iter().zip(&reference.jtj) {
                assert!((a - b).abs() <= 1e-12 * scale, "{a} vs {b}");
            }
            assert!((s.sse - reference.sse).abs() <= 1e-12 * s.sse);
            let sse = sum_of_squares_with(&net, p, &x, &y, Exec::Serial);
            assert_eq!(sse.to_bits(), sum_of_squares(&net, p, &x, &y).to_bits());
            assert_eq!(sse.to_bits(), s.sse.to_bits());
            // The constant block is the Gram matrix of [x, 1]: its (1, 1) entry counts.
            let d = x.len();
            assert_eq!(constant.values[(d + 1) * (d + 1) - 1], y.len() as f64);
            let x0x1: f64 = x[0].iter().zip(&x[1]).map(|(a, b)| a * b).sum();
            assert!((constant.values[1] - x0x1).abs() < 1e-9 * x0x1.abs().max(1.0));
        }
    }

    #[test]
    #[should_panic(expected = "belongs to other data")]
    fn a_constant_block_of_other_data_is_refused() {
        let (net, x, y) = problem(Activation::Tanh);
        let other = ConstantBlock::new(&x[..3], Exec::Serial);
        normal_equations_with(&net, &net.params, &x, &y, Exec::Serial, Some(&other));
    }
}
