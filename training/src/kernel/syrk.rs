//! The symmetric rank-`k` update `C += G'G` of one block of the Jacobian, upper triangle
//! only, by register-blocked micro-kernels (AVX-512, AVX2/FMA, portable).
//!
//! `G` is stored by sample: row `t` holds the `S` values of sample `t` (`S` a multiple of
//! 8, padded with zeros), so that `W` consecutive entries of `C`'s row index are one
//! vector (`W` = 8 for AVX-512 and the portable lanes, 4 for AVX2: a quarter of the
//! triangle's diagonal waste). `C` is stored by column (`c[b * S + a]` is entry `(a, b)`).
//!
//! Why the bits equal those of the GEMM (`matrixmultiply::dgemm`) this replaces: every
//! entry is its own lane, its sum over the block's samples runs in sample order as one
//! chain `acc = a_t * b_t + acc` from `+0` (fused where `matrixmultiply`'s kernel fuses:
//! x86-64 with FMA, aarch64), and the block's sum is added to `C` once, `c + acc`. Only
//! which entries share a register changes, never an entry's sequence of operations.

/// `WIDTH` `f64` lanes, one per entry of `C`.
pub(crate) trait Lanes: Copy {
    /// Lanes per vector (4 or 8).
    const WIDTH: usize;
    /// `+0` in every lane.
    fn zero() -> Self;
    /// `WIDTH` values from `p`.
    ///
    /// # Safety
    /// `p..p + WIDTH` readable.
    unsafe fn load(p: *const f64) -> Self;
    /// Writes the lanes to `p`.
    ///
    /// # Safety
    /// `p..p + WIDTH` writable.
    unsafe fn store(self, p: *mut f64);
    /// `x` in every lane.
    fn splat(x: f64) -> Self;
    /// `self * b + acc`, fused or not as the GEMM kernel of this machine is.
    fn mul_acc(self, b: Self, acc: Self) -> Self;
    /// `self + b`.
    fn add(self, b: Self) -> Self;
}

/// Portable lanes: multiply then add (as `matrixmultiply`'s AVX-without-FMA and fallback
/// kernels), fused on aarch64 (as its NEON kernel).
#[derive(Clone, Copy)]
pub(crate) struct Portable([f64; 8]);

impl Lanes for Portable {
    const WIDTH: usize = 8;
    #[inline(always)]
    fn zero() -> Self {
        Self([0.0; 8])
    }
    #[inline(always)]
    unsafe fn load(p: *const f64) -> Self {
        // SAFETY: the caller guarantees 8 readable values.
        Self(unsafe { p.cast::<[f64; 8]>().read_unaligned() })
    }
    #[inline(always)]
    unsafe fn store(self, p: *mut f64) {
        // SAFETY: the caller guarantees 8 writable values.
        unsafe { p.cast::<[f64; 8]>().write_unaligned(self.0) }
    }
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Self([x; 8])
    }
    #[inline(always)]
    fn mul_acc(self, b: Self, acc: Self) -> Self {
        let mut r = acc.0;
        for ((r, a), b) in r.iter_mut().zip(self.0).zip(b.0) {
            #[cfg(target_arch = "aarch64")]
            {
                *r = a.mul_add(b, *r);
            }
            #[cfg(not(target_arch = "aarch64"))]
            {
                *r += a * b;
            }
        }
        Self(r)
    }
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        let mut r = self.0;
        for (r, b) in r.iter_mut().zip(b.0) {
            *r += b;
        }
        Self(r)
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use x86::{Avx2, Avx512};

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::Lanes;
    use std::arch::x86_64::*;

    /// One AVX-512 register. Only used inside functions compiled with `avx512f`.
    #[derive(Clone, Copy)]
    pub(crate) struct Avx512(__m512d);

    impl Lanes for Avx512 {
        const WIDTH: usize = 8;
        #[inline(always)]
        fn zero() -> Self {
            // SAFETY: only reached from code compiled (and dispatched) with avx512f.
            Self(unsafe { _mm512_setzero_pd() })
        }
        #[inline(always)]
        unsafe fn load(p: *const f64) -> Self {
            // SAFETY: 8 readable values (caller), avx512f (dispatch).
            Self(unsafe { _mm512_loadu_pd(p) })
        }
        #[inline(always)]
        unsafe fn store(self, p: *mut f64) {
            // SAFETY: 8 writable values (caller), avx512f (dispatch).
            unsafe { _mm512_storeu_pd(p, self.0) }
        }
        #[inline(always)]
        fn splat(x: f64) -> Self {
            // SAFETY: avx512f (dispatch).
            Self(unsafe { _mm512_set1_pd(x) })
        }
        #[inline(always)]
        fn mul_acc(self, b: Self, acc: Self) -> Self {
            // SAFETY: avx512f (dispatch).
            Self(unsafe { _mm512_fmadd_pd(self.0, b.0, acc.0) })
        }
        #[inline(always)]
        fn add(self, b: Self) -> Self {
            // SAFETY: avx512f (dispatch).
            Self(unsafe { _mm512_add_pd(self.0, b.0) })
        }
    }

    /// One AVX2 register with FMA. Only used inside functions compiled with `avx2,fma`.
    #[derive(Clone, Copy)]
    pub(crate) struct Avx2(__m256d);

    impl Lanes for Avx2 {
        const WIDTH: usize = 4;
        #[inline(always)]
        fn zero() -> Self {
            // SAFETY: avx2 (dispatch).
            Self(unsafe { _mm256_setzero_pd() })
        }
        #[inline(always)]
        unsafe fn load(p: *const f64) -> Self {
            // SAFETY: 4 readable values (caller), avx2 (dispatch).
            Self(unsafe { _mm256_loadu_pd(p) })
        }
        #[inline(always)]
        unsafe fn store(self, p: *mut f64) {
            // SAFETY: 4 writable values (caller), avx2 (dispatch).
            unsafe { _mm256_storeu_pd(p, self.0) }
        }
        #[inline(always)]
        fn splat(x: f64) -> Self {
            // SAFETY: avx2 (dispatch).
            Self(unsafe { _mm256_set1_pd(x) })
        }
        #[inline(always)]
        fn mul_acc(self, b: Self, acc: Self) -> Self {
            // SAFETY: fma (dispatch).
            Self(unsafe { _mm256_fmadd_pd(self.0, b.0, acc.0) })
        }
        #[inline(always)]
        fn add(self, b: Self) -> Self {
            // SAFETY: avx2 (dispatch).
            Self(unsafe { _mm256_add_pd(self.0, b.0) })
        }
    }
}

/// One register tile: rows `row..row + W * vectors` of `C` times columns
/// `col..col + cols` (`W` the plan's lanes per vector).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Tile {
    row: usize,
    vectors: usize,
    col: usize,
    cols: usize,
}

/// Which entries of `C` one block update needs, as register tiles.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Plan {
    /// Row stride of `G` and `C` (a multiple of 8).
    pub stride: usize,
    /// Lanes per vector the tiles are cut for ([`Lanes::WIDTH`]).
    lanes: usize,
    tiles: Vec<Tile>,
}

/// Largest tile (lanes per vector, row vectors, columns) per lane type: accumulators,
/// row vectors and a broadcast stay in registers (AVX-512: 16 + 2 + 1 of 32 registers;
/// AVX2: 12 + 2 + 1 of 16; 3 vectors x 4 columns would need all 16, and the compiler
/// then keeps accumulators on the stack: 25 % slower on AVX2 forced on a Zen 4). AVX2's
/// vectors of 4 rows cut the entries computed beyond the triangle: PGNN-II n = 2 with
/// its constant block computes 452 entries a sample with them, 536 with vectors of 8.
pub(crate) const AVX512_TILE: (usize, usize, usize) = (8, 2, 8);
/// See [`AVX512_TILE`].
pub(crate) const AVX2_TILE: (usize, usize, usize) = (4, 2, 6);
/// See [`AVX512_TILE`].
pub(crate) const PORTABLE_TILE: (usize, usize, usize) = (8, 1, 4);

impl Plan {
    /// The entries `(a, b)` with `a < rows`, `a <= b <= last_col` of a `G` with `width`
    /// columns, except that rows `a >= only_last_from` need only column `last_col` (their
    /// other entries are known: PGNN-II's constant physics block). `tile` is the
    /// largest register tile (lanes per vector, row vectors, columns).
    pub fn new(
        width: usize,
        rows: usize,
        last_col: usize,
        only_last_from: usize,
        tile: (usize, usize, usize),
    ) -> Self {
        let stride = width.div_ceil(8) * 8;
        let (w, max_vectors, max_cols) = tile;
        assert!(w > 0 && stride.is_multiple_of(w) && max_vectors > 0 && max_cols > 0);
        let mut tiles = Vec::new();
        let mut push = |row: usize, vectors: usize, from: usize, to: usize| {
            if from > to {
                return;
            }
            // Columns from..=to in pieces of at most max_cols, as even as possible.
            let n = to + 1 - from;
            let pieces = n.div_ceil(max_cols);
            let mut col = from;
            for k in 0..pieces {
                let cols = n / pieces + usize::from(k < n % pieces);
                tiles.push(Tile {
                    row,
                    vectors,
                    col,
                    cols,
                });
                col += cols;
            }
        };
        let mut row = 0;
        while row < rows {
            if row >= only_last_from {
                push(row, 1, last_col, last_col);
                row += w;
                continue;
            }
            // A band of k row vectors: column c of its diagonal part needs the vectors
            // up to c's own, the columns right of it all k.
            let mut k = 1;
            while k < max_vectors && row + k * w < rows && row + k * w < only_last_from {
                k += 1;
            }
            for v in 0..k - 1 {
                push(
                    row,
                    v + 1,
                    row + v * w,
                    (row + (v + 1) * w - 1).min(last_col),
                );
            }
            push(row, k, row + (k - 1) * w, last_col);
            row += k * w;
        }
        Self {
            stride,
            lanes: w,
            tiles,
        }
    }

    /// `C += G'G` on the planned entries; `g` holds `len` rows of `stride` values, `c`
    /// `stride * stride` values.
    #[inline(always)]
    pub fn update<V: Lanes>(&self, g: &[f64], len: usize, c: &mut [f64]) {
        let s = self.stride;
        assert!(g.len() >= len * s && c.len() >= s * s && self.lanes == V::WIDTH);
        for t in &self.tiles {
            assert!(t.row + V::WIDTH * t.vectors <= s && t.col + t.cols <= s);
            // SAFETY: the asserts bound every load of `g` (rows < len, values < stride)
            // and every load and store of `c` (columns < stride, rows < stride).
            unsafe {
                let (g, c) = (g.as_ptr(), c.as_mut_ptr());
                match (t.vectors, t.cols) {
                    (1, 1) => tile::<V, 1, 1>(g, s, len, t.row, t.col, c),
                    (1, 2) => tile::<V, 1, 2>(g, s, len, t.row, t.col, c),
                    (1, 3) => tile::<V, 1, 3>(g, s, len, t.row, t.col, c),
                    (1, 4) => tile::<V, 1, 4>(g, s, len, t.row, t.col, c),
                    (1, 5) => tile::<V, 1, 5>(g, s, len, t.row, t.col, c),
                    (1, 6) => tile::<V, 1, 6>(g, s, len, t.row, t.col, c),
                    (1, 7) => tile::<V, 1, 7>(g, s, len, t.row, t.col, c),
                    (1, 8) => tile::<V, 1, 8>(g, s, len, t.row, t.col, c),
                    (2, 1) => tile::<V, 2, 1>(g, s, len, t.row, t.col, c),
                    (2, 2) => tile::<V, 2, 2>(g, s, len, t.row, t.col, c),
                    (2, 3) => tile::<V, 2, 3>(g, s, len, t.row, t.col, c),
                    (2, 4) => tile::<V, 2, 4>(g, s, len, t.row, t.col, c),
                    (2, 5) => tile::<V, 2, 5>(g, s, len, t.row, t.col, c),
                    (2, 6) => tile::<V, 2, 6>(g, s, len, t.row, t.col, c),
                    (2, 7) => tile::<V, 2, 7>(g, s, len, t.row, t.col, c),
                    (2, 8) => tile::<V, 2, 8>(g, s, len, t.row, t.col, c),
                    (3, 1) => tile::<V, 3, 1>(g, s, len, t.row, t.col, c),
                    (3, 2) => tile::<V, 3, 2>(g, s, len, t.row, t.col, c),
                    (3, 3) => tile::<V, 3, 3>(g, s, len, t.row, t.col, c),
                    (3, 4) => tile::<V, 3, 4>(g, s, len, t.row, t.col, c),
                    other => unreachable!("tile shape {other:?} beyond the planned maximum"),
                }
            }
        }
    }
}

/// The accumulators of one tile stay in registers over the block's samples.
///
/// # Safety
/// `g` holds `len` rows of `s` values, `c` `s * s`; `row + V::WIDTH * RV <= s`,
/// `col + C <= s`.
#[inline(always)]
unsafe fn tile<V: Lanes, const RV: usize, const C: usize>(
    g: *const f64,
    s: usize,
    len: usize,
    row: usize,
    col: usize,
    c: *mut f64,
) {
    let mut acc = [[V::zero(); C]; RV];
    for t in 0..len {
        // SAFETY: within the bounds the caller guarantees.
        unsafe {
            let base = g.add(t * s);
            let mut a = [V::zero(); RV];
            for (v, a) in a.iter_mut().enumerate() {
                *a = V::load(base.add(row + V::WIDTH * v));
            }
            for k in 0..C {
                let b = V::splat(*base.add(col + k));
                for v in 0..RV {
                    acc[v][k] = a[v].mul_acc(b, acc[v][k]);
                }
            }
        }
    }
    for (v, acc) in acc.iter().enumerate() {
        for (k, acc) in acc.iter().enumerate() {
            // SAFETY: within the bounds the caller guarantees.
            unsafe {
                let p = c.add((col + k) * s + row + V::WIDTH * v);
                V::load(p).add(*acc).store(p);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Entries covered by a plan, each exactly once.
    fn covered(plan: &Plan) -> Vec<(usize, usize)> {
        let mut v: Vec<_> = plan
            .tiles
            .iter()
            .flat_map(|t| {
                (t.row..t.row + plan.lanes * t.vectors)
                    .flat_map(move |a| (t.col..t.col + t.cols).map(move |b| (a, b)))
            })
            .collect();
        let n = v.len();
        v.sort();
        v.dedup();
        assert_eq!(v.len(), n, "an entry is computed twice");
        v
    }

    #[test]
    fn plans_cover_the_needed_entries_with_tiles_in_registers() {
        for tile in [AVX512_TILE, AVX2_TILE, PORTABLE_TILE] {
            for (p, constant) in [(29, 20), (29, 29), (15, 15), (49, 40), (9, 9)] {
                let plan = Plan::new(p + 1, p, p, constant, tile);
                assert_eq!(plan.stride % 8, 0);
                let c = covered(&plan);
                for a in 0..p {
                    for b in a..=p {
                        let needed = a < constant || b == p;
                        assert!(
                            !needed || c.binary_search(&(a, b)).is_ok(),
                            "({a}, {b}) of P = {p}"
                        );
                    }
                }
                assert!(
                    plan.tiles
                        .iter()
                        .all(|t| t.vectors <= tile.1 && t.cols <= tile.2)
                );
            }
        }
        // PGNN-II n = 2 with its constant block: 67 vectors of 8 per sample, not the 72
        // of the whole triangle.
        let lanes = |plan: &Plan| plan.tiles.iter().map(|t| t.vectors * t.cols).sum::<usize>();
        assert_eq!(lanes(&Plan::new(30, 29, 29, 20, AVX512_TILE)), 67);
        assert_eq!(lanes(&Plan::new(30, 29, 29, 29, AVX512_TILE)), 72);
        // AVX2: 113 vectors of 4 (452 entries, not 536).
        assert_eq!(lanes(&Plan::new(30, 29, 29, 20, AVX2_TILE)), 113);
        assert_eq!(lanes(&Plan::new(30, 29, 29, 20, (4, 3, 4))), 113);
    }

    #[test]
    fn the_update_equals_the_per_entry_chain() {
        let (width, len) = (13, 37);
        let plan = Plan::new(width, width, width - 1, width, PORTABLE_TILE);
        let s = plan.stride;
        let mut g = vec![0.0; len * s];
        for t in 0..len {
            for k in 0..width {
                g[t * s + k] = ((t * 31 + k * 17) % 23) as f64 / 7.0 - 1.3;
            }
        }
        let mut c = vec![0.5; s * s];
        plan.update::<Portable>(&g, len, &mut c);
        for a in 0..width {
            for b in a..width {
                let mut acc: f64 = 0.0;
                for t in 0..len {
                    let (x, y) = (g[t * s + a], g[t * s + b]);
                    acc = if cfg!(target_arch = "aarch64") {
                        x.mul_add(y, acc)
                    } else {
                        acc + x * y
                    };
                }
                assert_eq!(c[b * s + a].to_bits(), (0.5 + acc).to_bits(), "({a}, {b})");
            }
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    unsafe fn update_avx512(plan: &Plan, g: &[f64], len: usize, c: &mut [f64]) {
        plan.update::<Avx512>(g, len, c);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn update_avx2(plan: &Plan, g: &[f64], len: usize, c: &mut [f64]) {
        plan.update::<Avx2>(g, len, c);
    }

    /// The trained networks keep their bits: on a block of PGNN-II n = 2's shape, the
    /// SIMD micro-kernels give every needed entry exactly as the `matrixmultiply` GEMM
    /// `C += G'G` the kernel used before.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_micro_kernels_give_the_bits_of_the_gemm_they_replaced() {
        let width = 30;
        for len in [128, 77, 1] {
            let plan = Plan::new(width, width - 1, width - 1, 20, AVX512_TILE);
            let s = plan.stride;
            let mut g = vec![0.0; 128 * s];
            for t in 0..len {
                for k in 0..width {
                    let x = ((t * 7919 + k * 104_729) % 1009) as f64 / 1009.0 - 0.5;
                    g[t * s + k] = x * 10f64.powi((k % 5) as i32 - 2);
                }
            }
            let start = |a: usize, b: usize| ((a * 31 + b * 7) % 13) as f64 * 0.37;
            let mut want: Vec<f64> = (0..width * width)
                .map(|k| start(k / width, k % width))
                .collect();
            // SAFETY: A = G' (rows k, stride s by sample), B = G, C row-major width^2.
            unsafe {
                matrixmultiply::dgemm(
                    width,
                    len,
                    width,
                    1.0,
                    g.as_ptr(),
                    1,
                    s as isize,
                    g.as_ptr(),
                    s as isize,
                    1,
                    1.0,
                    want.as_mut_ptr(),
                    width as isize,
                    1,
                );
            }
            type Update = unsafe fn(&Plan, &[f64], usize, &mut [f64]);
            let mut kernels: Vec<(&str, Plan, Update)> = Vec::new();
            if std::is_x86_feature_detected!("avx512f") {
                kernels.push(("avx512", plan.clone(), update_avx512));
            }
            if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
                let plan = Plan::new(width, width - 1, width - 1, 20, AVX2_TILE);
                kernels.push(("avx2", plan, update_avx2));
            }
            assert!(!kernels.is_empty() || !std::is_x86_feature_detected!("fma"));
            for (name, plan, update) in kernels {
                let mut c = vec![0.0; s * s];
                for a in 0..width {
                    for b in 0..width {
                        c[b * s + a] = start(a, b);
                    }
                }
                // SAFETY: the CPU has the features (checked above).
                unsafe { update(&plan, &g, len, &mut c) };
                for a in 0..width - 1 {
                    for b in a..width {
                        if a < 20 || b == width - 1 {
                            assert_eq!(
                                c[b * s + a].to_bits(),
                                want[a * width + b].to_bits(),
                                "{name} ({a}, {b}) of a block of {len}"
                            );
                        }
                    }
                }
            }
        }
    }
}
