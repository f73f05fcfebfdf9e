//! The inner loops of the ETDRK4 step and of the pointwise products, on interleaved complex
//! arrays: portable loops, and on x86-64 processors with AVX the same operations two complex
//! numbers at a time (a product `c·z` as `addsub(re(c)·z, im(c)·swap(z))`, which keeps the
//! operands of each real product and sum of the portable loop, so both give the same bits).

use num_complex::Complex64;

#[cfg(test)]
thread_local! {
    /// Tests set this to run the portable loops on a processor with AVX (this thread only).
    static PORTABLE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Run `f` with the portable loops on this thread, whatever the processor has.
#[cfg(test)]
pub(crate) fn portable<R>(f: impl FnOnce() -> R) -> R {
    PORTABLE.with(|p| p.set(true));
    let r = f();
    PORTABLE.with(|p| p.set(false));
    r
}

/// Whether the AVX loops can run here (checked once, then cached by the standard library).
#[inline(always)]
fn avx() -> bool {
    #[cfg(test)]
    if PORTABLE.with(|p| p.get()) {
        return false;
    }
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// `t = e₂·y` and `u = e·y`, position by position (the parts of the ETDRK4 stages and of its
/// last combination that do not depend on 𝓝).
pub(crate) fn start(
    e2: &[Complex64],
    e: &[Complex64],
    y: &[Complex64],
    t: &mut [Complex64],
    u: &mut [Complex64],
) {
    let n = y.len();
    let (e2, e, t, u) = (&e2[..n], &e[..n], &mut t[..n], &mut u[..n]);
    #[cfg(target_arch = "x86_64")]
    if avx() {
        // SAFETY: the processor has AVX (checked just above); the slices have length n
        unsafe { x86::start(e2, e, y, t, u) };
        return;
    }
    for p in 0..n {
        t[p] = e2[p] * y[p];
        u[p] = e[p] * y[p];
    }
}

/// `a = t + q·m` and `ea = e₂·a`, position by position (the stage a of ETDRK4, and the part
/// of the stage c that it gives).
pub(crate) fn stage_a(
    t: &[Complex64],
    q: &[Complex64],
    m: &[Complex64],
    e2: &[Complex64],
    a: &mut [Complex64],
    ea: &mut [Complex64],
) {
    let n = a.len();
    let (t, q, m, e2, ea) = (&t[..n], &q[..n], &m[..n], &e2[..n], &mut ea[..n]);
    #[cfg(target_arch = "x86_64")]
    if avx() {
        // SAFETY: as in start
        unsafe { x86::stage_a(t, q, m, e2, a, ea) };
        return;
    }
    for p in 0..n {
        a[p] = t[p] + q[p] * m[p];
        ea[p] = e2[p] * a[p];
    }
}

/// `out = t + q·m`, position by position (the stage b of ETDRK4).
pub(crate) fn stage_b(t: &[Complex64], q: &[Complex64], m: &[Complex64], out: &mut [Complex64]) {
    let n = out.len();
    let (t, q, m) = (&t[..n], &q[..n], &m[..n]);
    #[cfg(target_arch = "x86_64")]
    if avx() {
        // SAFETY: as in start
        unsafe { x86::stage_b(t, q, m, out) };
        return;
    }
    for p in 0..n {
        out[p] = t[p] + q[p] * m[p];
    }
}

/// `out = ea + q·(2b − c)`, position by position (the stage c of ETDRK4).
pub(crate) fn stage_c(
    ea: &[Complex64],
    q: &[Complex64],
    b: &[Complex64],
    c: &[Complex64],
    out: &mut [Complex64],
) {
    let n = out.len();
    let (ea, q, b, c) = (&ea[..n], &q[..n], &b[..n], &c[..n]);
    #[cfg(target_arch = "x86_64")]
    if avx() {
        // SAFETY: as in start
        unsafe { x86::stage_c(ea, q, b, c, out) };
        return;
    }
    for p in 0..n {
        out[p] = ea[p] + q[p] * (2.0 * b[p] - c[p]);
    }
}

/// The coefficients of the last combination of ETDRK4, per position.
pub(crate) struct Last<'a> {
    pub(crate) f1: &'a [Complex64],
    pub(crate) f2: &'a [Complex64],
    pub(crate) f3: &'a [Complex64],
}

/// `y = u + f₁·a + f₂·(b + c) + f₃·d`, position by position (the end of an ETDRK4 step, with
/// u = e·y and a, b, c, d the nonlinear parts of the stages); whether every result is finite.
pub(crate) fn last_stage(
    k: &Last<'_>,
    u: &[Complex64],
    a: &[Complex64],
    b: &[Complex64],
    c: &[Complex64],
    d: &[Complex64],
    y: &mut [Complex64],
) -> bool {
    let n = y.len();
    let (f1, f2, f3) = (&k.f1[..n], &k.f2[..n], &k.f3[..n]);
    let (u, a, b, c, d) = (&u[..n], &a[..n], &b[..n], &c[..n], &d[..n]);
    #[cfg(target_arch = "x86_64")]
    if avx() {
        // SAFETY: as in start
        return unsafe { x86::last_stage(f1, f2, f3, u, a, b, c, d, y) };
    }
    let mut finite = true;
    for p in 0..n {
        y[p] = u[p] + f1[p] * a[p] + f2[p] * (b[p] + c[p]) + f3[p] * d[p];
        finite &= y[p].re.is_finite() & y[p].im.is_finite();
    }
    finite
}

/// A term `y·s` of [`row_pairs`]: s the real part of x (or its imaginary part, if
/// `imaginary`), a real entry, and y a pair of entries.
#[derive(Clone, Copy)]
pub(crate) struct Term<'a> {
    pub(crate) x: &'a [Complex64],
    pub(crate) imaginary: bool,
    pub(crate) y: &'a [Complex64],
}

impl<'a> Term<'a> {
    /// The term on the first n positions.
    fn cut(self, n: usize) -> Term<'a> {
        Term {
            x: &self.x[..n],
            imaginary: self.imaginary,
            y: &self.y[..n],
        }
    }

    #[inline(always)]
    fn at(&self, p: usize) -> Complex64 {
        let s = if self.imaginary {
            self.x[p].im
        } else {
            self.x[p].re
        };
        self.y[p] * s
    }
}

/// `o = o + (y₀s₀ + y₁s₁)·c` position by position, without `o` on the right if `first` and
/// without the second term if there is none: two terms of a product of the paired layout (a
/// real entry times a pair of entries) in one pass.
pub(crate) fn row_pairs(
    o: &mut [Complex64],
    first: bool,
    c: f64,
    t0: Term<'_>,
    t1: Option<Term<'_>>,
) {
    let n = o.len();
    let (t0, t1) = (t0.cut(n), t1.map(|t| t.cut(n)));
    #[cfg(target_arch = "x86_64")]
    if avx() {
        // SAFETY: as in start
        unsafe { x86::row_pairs(o, first, c, t0, t1) };
        return;
    }
    for (p, o) in o.iter_mut().enumerate() {
        let mut v = t0.at(p);
        if let Some(t1) = t1 {
            v += t1.at(p);
        }
        *o = if first { v * c } else { *o + v * c };
    }
}

/// `z = a + ib` position by position (for coefficients: ẑ = â + i b̂).
pub(crate) fn pack_pair(a: &[Complex64], b: &[Complex64], z: &mut [Complex64]) {
    let n = z.len();
    let (a, b) = (&a[..n], &b[..n]);
    #[cfg(target_arch = "x86_64")]
    if avx() {
        // SAFETY: as in start
        unsafe { x86::pack_pair(a, b, z) };
        return;
    }
    for p in 0..n {
        z[p] = Complex64::new(a[p].re - b[p].im, a[p].im + b[p].re);
    }
}

/// The coefficients of two real functions a, b from those of z = a + ib (n of each, FFT
/// order): â_k = (ẑ_k + conj ẑ_{−k})/2 and b̂_k = (ẑ_k − conj ẑ_{−k})/2i, each computed for
/// k = 0…n/2 and written at −k as its conjugate (so both are exactly those of real functions).
pub(crate) fn unpack_pair(z: &[Complex64], a: &mut [Complex64], mut b: Option<&mut [Complex64]>) {
    let n = z.len();
    let a = &mut a[..n];
    let mut b = b.as_mut().map(|b| &mut b[..n]);
    let one = |k: usize, a: &mut [Complex64], b: &mut Option<&mut [Complex64]>| {
        let j = if k == 0 { 0 } else { n - k };
        let (p, q) = (z[k], z[j].conj());
        let ak = (p + q) * 0.5;
        a[k] = ak;
        a[j] = ak.conj();
        if let Some(b) = b {
            let r = (p - q) * 0.5;
            let bk = Complex64::new(r.im, -r.re);
            b[k] = bk;
            b[j] = bk.conj();
        }
    };
    one(0, a, &mut b);
    let mut k = 1;
    #[cfg(target_arch = "x86_64")]
    if avx() && n >= 8 {
        // SAFETY: as in start; it handles k = 1 … 2⌊(n/2 − 1)/2⌋, pairs of positions
        // whose mirror images n − k − 1, n − k lie above n/2
        k = unsafe { x86::unpack_pair(z, a, b.as_deref_mut()) };
    }
    while k <= n / 2 {
        one(k, a, &mut b);
        k += 1;
    }
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    //! AVX versions: two complex numbers per 256-bit register, the odd last one (if any) by
    //! the portable formula.
    use num_complex::Complex64;
    use std::arch::x86_64::*;

    /// Two complex numbers from `s[p..p + 2]`.
    #[inline(always)]
    unsafe fn load(s: &[Complex64], p: usize) -> __m256d {
        debug_assert!(p + 2 <= s.len());
        _mm256_loadu_pd(s.as_ptr().add(p) as *const f64)
    }

    #[inline(always)]
    unsafe fn store(s: &mut [Complex64], p: usize, v: __m256d) {
        debug_assert!(p + 2 <= s.len());
        _mm256_storeu_pd(s.as_mut_ptr().add(p) as *mut f64, v)
    }

    /// `c·z` for two complex numbers: (c_r z_r − c_i z_i, c_r z_i + c_i z_r), as
    /// num-complex computes it.
    #[inline(always)]
    unsafe fn mul(c: __m256d, z: __m256d) -> __m256d {
        let cr = _mm256_movedup_pd(c);
        let ci = _mm256_permute_pd(c, 0b1111);
        let zs = _mm256_permute_pd(z, 0b0101);
        _mm256_addsub_pd(_mm256_mul_pd(cr, z), _mm256_mul_pd(ci, zs))
    }

    #[target_feature(enable = "avx")]
    pub(super) unsafe fn start(
        e2: &[Complex64],
        e: &[Complex64],
        y: &[Complex64],
        t: &mut [Complex64],
        u: &mut [Complex64],
    ) {
        let n = y.len();
        let mut p = 0;
        while p + 2 <= n {
            let yv = load(y, p);
            store(t, p, mul(load(e2, p), yv));
            store(u, p, mul(load(e, p), yv));
            p += 2;
        }
        for p in p..n {
            t[p] = e2[p] * y[p];
            u[p] = e[p] * y[p];
        }
    }

    #[target_feature(enable = "avx")]
    pub(super) unsafe fn stage_a(
        t: &[Complex64],
        q: &[Complex64],
        m: &[Complex64],
        e2: &[Complex64],
        a: &mut [Complex64],
        ea: &mut [Complex64],
    ) {
        let n = a.len();
        let mut p = 0;
        while p + 2 <= n {
            let av = _mm256_add_pd(load(t, p), mul(load(q, p), load(m, p)));
            store(a, p, av);
            store(ea, p, mul(load(e2, p), av));
            p += 2;
        }
        for p in p..n {
            a[p] = t[p] + q[p] * m[p];
            ea[p] = e2[p] * a[p];
        }
    }

    #[target_feature(enable = "avx")]
    pub(super) unsafe fn stage_b(
        t: &[Complex64],
        q: &[Complex64],
        m: &[Complex64],
        out: &mut [Complex64],
    ) {
        let n = out.len();
        let mut p = 0;
        while p + 2 <= n {
            store(
                out,
                p,
                _mm256_add_pd(load(t, p), mul(load(q, p), load(m, p))),
            );
            p += 2;
        }
        for p in p..n {
            out[p] = t[p] + q[p] * m[p];
        }
    }

    #[target_feature(enable = "avx")]
    pub(super) unsafe fn stage_c(
        ea: &[Complex64],
        q: &[Complex64],
        b: &[Complex64],
        c: &[Complex64],
        out: &mut [Complex64],
    ) {
        let n = out.len();
        let two = _mm256_set1_pd(2.0);
        let mut p = 0;
        while p + 2 <= n {
            let m = _mm256_sub_pd(_mm256_mul_pd(two, load(b, p)), load(c, p));
            store(out, p, _mm256_add_pd(load(ea, p), mul(load(q, p), m)));
            p += 2;
        }
        for p in p..n {
            out[p] = ea[p] + q[p] * (2.0 * b[p] - c[p]);
        }
    }

    #[allow(clippy::too_many_arguments)]
    #[target_feature(enable = "avx")]
    pub(super) unsafe fn last_stage(
        f1: &[Complex64],
        f2: &[Complex64],
        f3: &[Complex64],
        u: &[Complex64],
        a: &[Complex64],
        b: &[Complex64],
        c: &[Complex64],
        d: &[Complex64],
        y: &mut [Complex64],
    ) -> bool {
        let n = y.len();
        // s − s is NaN exactly where s is not finite
        let mut bad = _mm256_setzero_pd();
        let mut p = 0;
        while p + 2 <= n {
            let s = _mm256_add_pd(load(u, p), mul(load(f1, p), load(a, p)));
            let bc = _mm256_add_pd(load(b, p), load(c, p));
            let s = _mm256_add_pd(s, mul(load(f2, p), bc));
            let s = _mm256_add_pd(s, mul(load(f3, p), load(d, p)));
            store(y, p, s);
            let z = _mm256_sub_pd(s, s);
            bad = _mm256_or_pd(bad, _mm256_cmp_pd(z, z, _CMP_UNORD_Q));
            p += 2;
        }
        let mut finite = _mm256_movemask_pd(bad) == 0;
        for p in p..n {
            y[p] = u[p] + f1[p] * a[p] + f2[p] * (b[p] + c[p]) + f3[p] * d[p];
            finite &= y[p].re.is_finite() & y[p].im.is_finite();
        }
        finite
    }

    /// A term's real entries as they multiply the pairs: the control of
    /// `_mm256_permutevar_pd` that repeats the real part (0) or the imaginary part (2) of each
    /// complex number.
    #[inline(always)]
    unsafe fn selector(t: &super::Term<'_>) -> __m256i {
        _mm256_set1_epi64x(if t.imaginary { 2 } else { 0 })
    }

    /// `y·s` at positions p, p + 1 of a term, with its selector.
    #[inline(always)]
    unsafe fn term(t: &super::Term<'_>, sel: __m256i, p: usize) -> __m256d {
        let s = _mm256_permutevar_pd(load(t.x, p), sel);
        _mm256_mul_pd(load(t.y, p), s)
    }

    #[target_feature(enable = "avx")]
    pub(super) unsafe fn row_pairs(
        o: &mut [Complex64],
        first: bool,
        c: f64,
        t0: super::Term<'_>,
        t1: Option<super::Term<'_>>,
    ) {
        match (first, t1) {
            (true, Some(t1)) => pairs::<true, true>(o, c, t0, t1),
            (false, Some(t1)) => pairs::<false, true>(o, c, t0, t1),
            (true, None) => pairs::<true, false>(o, c, t0, t0),
            (false, None) => pairs::<false, false>(o, c, t0, t0),
        }
    }

    /// [`row_pairs`] with `first` and the presence of the second term fixed, so that the loop
    /// has no branch (`t1` is ignored without `TWO`).
    #[inline(always)]
    unsafe fn pairs<const FIRST: bool, const TWO: bool>(
        o: &mut [Complex64],
        c: f64,
        t0: super::Term<'_>,
        t1: super::Term<'_>,
    ) {
        let n = o.len();
        let cv = _mm256_set1_pd(c);
        let (s0, s1) = (selector(&t0), selector(&t1));
        let mut p = 0;
        while p + 2 <= n {
            let mut v = term(&t0, s0, p);
            if TWO {
                v = _mm256_add_pd(v, term(&t1, s1, p));
            }
            v = _mm256_mul_pd(v, cv);
            if !FIRST {
                v = _mm256_add_pd(load(o, p), v);
            }
            store(o, p, v);
            p += 2;
        }
        for (p, o) in o.iter_mut().enumerate().skip(p) {
            let mut v = t0.at(p);
            if TWO {
                v += t1.at(p);
            }
            *o = if FIRST { v * c } else { *o + v * c };
        }
    }
    #[target_feature(enable = "avx")]
    pub(super) unsafe fn pack_pair(a: &[Complex64], b: &[Complex64], z: &mut [Complex64]) {
        let n = z.len();
        let mut p = 0;
        while p + 2 <= n {
            // (a_r − b_i, a_i + b_r)
            let bs = _mm256_permute_pd(load(b, p), 0b0101);
            store(z, p, _mm256_addsub_pd(load(a, p), bs));
            p += 2;
        }
        for p in p..n {
            z[p] = Complex64::new(a[p].re - b[p].im, a[p].im + b[p].re);
        }
    }

    /// The positions k, k + 1 for k = 1, 3, … while k + 1 < n/2, with their mirror images
    /// n − k − 1, n − k; returns the first k left for the portable loop.
    #[target_feature(enable = "avx")]
    pub(super) unsafe fn unpack_pair(
        z: &[Complex64],
        a: &mut [Complex64],
        mut b: Option<&mut [Complex64]>,
    ) -> usize {
        let n = z.len();
        let half = _mm256_set1_pd(0.5);
        // −0 in the imaginary parts: xor conjugates
        let conj = _mm256_setr_pd(0.0, -0.0, 0.0, -0.0);
        let mut k = 1;
        while k + 1 < n / 2 {
            let m = n - k - 1;
            let p = load(z, k);
            // [z_{n−k−1}, z_{n−k}] → [z_{n−k}, z_{n−k−1}], conjugated
            let q = _mm256_xor_pd(_mm256_permute2f128_pd(load(z, m), load(z, m), 0x01), conj);
            let ak = _mm256_mul_pd(_mm256_add_pd(p, q), half);
            store(a, k, ak);
            let ac = _mm256_xor_pd(ak, conj);
            store(a, m, _mm256_permute2f128_pd(ac, ac, 0x01));
            if let Some(b) = b.as_deref_mut() {
                let r = _mm256_mul_pd(_mm256_sub_pd(p, q), half);
                // (r_i, −r_r)
                let bk = _mm256_xor_pd(_mm256_permute_pd(r, 0b0101), conj);
                store(b, k, bk);
                let bc = _mm256_xor_pd(bk, conj);
                store(b, m, _mm256_permute2f128_pd(bc, bc, 0x01));
            }
            k += 2;
        }
        k
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random(rng: &mut ChaCha8Rng, n: usize) -> Vec<Complex64> {
        (0..n)
            .map(|_| Complex64::new(rng.gen_range(-2.0..2.0), rng.gen_range(-2.0..2.0)))
            .collect()
    }

    /// Packing two real functions' coefficients into those of a + ib and back is exact up to
    /// the rounding of one sum and one halving, and the AVX loops give the portable bits.
    #[test]
    fn pairs_pack_and_unpack() {
        pack_and_unpack();
        portable(pack_and_unpack);
    }

    fn pack_and_unpack() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        for n in [16usize, 18, 64] {
            // the coefficients of two real functions
            let real = |rng: &mut ChaCha8Rng| {
                let mut c = random(rng, n);
                c[0].im = 0.0;
                c[n / 2].im = 0.0;
                for k in 1..n / 2 {
                    c[n - k] = c[k].conj();
                }
                c
            };
            let (a, b) = (real(&mut rng), real(&mut rng));
            let mut z = vec![Complex64::new(0.0, 0.0); n];
            pack_pair(&a, &b, &mut z);
            for p in 0..n {
                assert_eq!(z[p], Complex64::new(a[p].re - b[p].im, a[p].im + b[p].re));
            }
            let (mut a2, mut b2) = (z.clone(), z.clone());
            unpack_pair(&z, &mut a2, Some(&mut b2));
            let mut a3 = z.clone();
            unpack_pair(&z, &mut a3, None);
            for k in 0..n {
                // the portable formula, bit for bit
                let j = (n - k) % n;
                let (p, q) = if k <= n / 2 {
                    (z[k], z[j].conj())
                } else {
                    (z[j], z[k].conj())
                };
                let (ak, r) = ((p + q) * 0.5, (p - q) * 0.5);
                let bk = Complex64::new(r.im, -r.re);
                let (ak, bk) = if k <= n / 2 {
                    (ak, bk)
                } else {
                    (ak.conj(), bk.conj())
                };
                assert_eq!((a2[k], b2[k], a3[k]), (ak, bk, ak), "n={n} k={k}");
                assert!((a2[k] - a[k]).norm() <= 1e-15 && (b2[k] - b[k]).norm() <= 1e-15);
            }
        }
    }

    /// The kernels give the bits of the formulas written with num-complex, for even and odd
    /// lengths: the AVX loops (where the processor has AVX) and the portable ones.
    #[test]
    fn kernels_agree_bit_for_bit_with_the_formulas() {
        kernels_against_formulas();
        portable(kernels_against_formulas);
    }

    fn kernels_against_formulas() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for n in [1usize, 2, 7, 64] {
            let v: Vec<Vec<Complex64>> = (0..9).map(|_| random(&mut rng, n)).collect();
            let (mut t, mut u) = (v[0].clone(), v[0].clone());
            start(&v[0], &v[1], &v[2], &mut t, &mut u);
            for p in 0..n {
                assert_eq!((t[p], u[p]), (v[0][p] * v[2][p], v[1][p] * v[2][p]));
            }
            let (mut a, mut ea) = (v[0].clone(), v[0].clone());
            stage_a(&v[0], &v[1], &v[2], &v[3], &mut a, &mut ea);
            for p in 0..n {
                let want = v[0][p] + v[1][p] * v[2][p];
                assert_eq!((a[p], ea[p]), (want, v[3][p] * want));
            }
            let mut out = vec![Complex64::new(0.0, 0.0); n];
            stage_b(&v[0], &v[1], &v[2], &mut out);
            for p in 0..n {
                assert_eq!(out[p], v[0][p] + v[1][p] * v[2][p]);
            }
            stage_c(&v[0], &v[1], &v[2], &v[3], &mut out);
            for p in 0..n {
                assert_eq!(out[p], v[0][p] + v[1][p] * (2.0 * v[2][p] - v[3][p]));
            }
            let k = Last {
                f1: &v[1],
                f2: &v[2],
                f3: &v[3],
            };
            let mut y = v[0].clone();
            assert!(last_stage(&k, &v[4], &v[5], &v[6], &v[7], &v[8], &mut y));
            for p in 0..n {
                let want =
                    v[4][p] + v[1][p] * v[5][p] + v[2][p] * (v[6][p] + v[7][p]) + v[3][p] * v[8][p];
                assert_eq!(y[p], want);
            }
            // an infinite or NaN input is reported, wherever it sits
            for (bad, at) in [(f64::INFINITY, 0usize), (f64::NAN, n - 1)] {
                let mut d = v[8].clone();
                d[at].im = bad;
                let mut y = v[0].clone();
                assert!(!last_stage(&k, &v[4], &v[5], &v[6], &v[7], &d, &mut y));
            }
            for (first, im0, im1, two) in [
                (false, false, true, true),
                (true, true, false, true),
                (false, true, true, false),
                (true, false, false, false),
            ] {
                let t0 = Term {
                    x: &v[0],
                    imaginary: im0,
                    y: &v[1],
                };
                let t1 = Term {
                    x: &v[3],
                    imaginary: im1,
                    y: &v[4],
                };
                let mut o = v[2].clone();
                row_pairs(&mut o, first, 0.37, t0, two.then_some(t1));
                for p in 0..n {
                    let s0 = if im0 { v[0][p].im } else { v[0][p].re };
                    let s1 = if im1 { v[3][p].im } else { v[3][p].re };
                    let mut want = v[1][p] * s0;
                    if two {
                        want += v[4][p] * s1;
                    }
                    want = if first {
                        want * 0.37
                    } else {
                        v[2][p] + want * 0.37
                    };
                    assert_eq!(o[p], want);
                }
            }
        }
    }
}
