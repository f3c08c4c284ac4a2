//! The instruction sets lane code runs on: each is a zero-sized token type implementing [`Isa`],
//! its primitive operations intrinsics of that instruction set. A token exists only where its
//! instruction set does ([`super::dispatch`] makes them after checking the CPU), so holding one
//! is the proof that its operations may run; every operation takes it by value.

/// An instruction set's lane primitives. `V` holds [`Isa::W`] f64 values, `M` as many conditions.
/// All operations are `#[inline(always)]`: inlined into the `#[target_feature]` wrapper that
/// [`super::dispatch`] calls, they compile to that instruction set.
pub trait Isa: Copy + Send + Sync + std::fmt::Debug + 'static {
    /// Lanes per vector.
    const W: usize;
    /// `mul_add` is fused (one rounding).
    const FMA: bool;
    /// W f64 values.
    type V: Copy + Send + Sync + std::fmt::Debug;
    /// W conditions.
    type M: Copy + Send + Sync + std::fmt::Debug;
    /// Every lane `v`.
    fn splat(self, v: f64) -> Self::V;
    /// Lanes `s[..W]` (panics if `s` is shorter).
    fn load(self, s: &[f64]) -> Self::V;
    /// The lanes into `out[..W]`.
    fn store(self, v: Self::V, out: &mut [f64; 8]);
    /// a + b.
    fn add(self, a: Self::V, b: Self::V) -> Self::V;
    /// a − b.
    fn sub(self, a: Self::V, b: Self::V) -> Self::V;
    /// a · b.
    fn mul(self, a: Self::V, b: Self::V) -> Self::V;
    /// a / b.
    fn div(self, a: Self::V, b: Self::V) -> Self::V;
    /// √a (correctly rounded, IEEE 754).
    fn sqrt(self, a: Self::V) -> Self::V;
    /// a · b + c (fused where [`Isa::FMA`]).
    fn mul_add(self, a: Self::V, b: Self::V, c: Self::V) -> Self::V;
    /// Bitwise exclusive or of the representations (sign flips).
    fn xor(self, a: Self::V, b: Self::V) -> Self::V;
    /// |a|.
    fn abs(self, a: Self::V) -> Self::V;
    /// a < b (false for NaN).
    fn lt(self, a: Self::V, b: Self::V) -> Self::M;
    /// a ≤ b (false for NaN).
    fn le(self, a: Self::V, b: Self::V) -> Self::M;
    /// Where `m`: a, else b.
    fn select(self, m: Self::M, a: Self::V, b: Self::V) -> Self::V;
    /// Any condition true.
    fn any(self, m: Self::M) -> bool;
    /// Not m.
    fn not(self, m: Self::M) -> Self::M;
    /// a and b.
    fn and(self, a: Self::M, b: Self::M) -> Self::M;
    /// a or b.
    fn or(self, a: Self::M, b: Self::M) -> Self::M;
    /// The sum of the lanes: the upper half added to the lower half, repeatedly (a fixed order).
    fn reduce_sum(self, v: Self::V) -> f64;
    /// From `y` = q + 1.5·2⁵² (an integer q held in the low mantissa bits): q odd, and the sign
    /// bits of sin and cos for quadrant q mod 4 (bit 1 of q; bit 1 xor bit 0).
    fn quadrant(self, y: Self::V) -> (Self::M, Self::V, Self::V);
    /// From `y` = q + 1.5·2⁵² (an integer q held in the low mantissa bits), q ∈ [−1022, 1023]:
    /// 2^q exactly (its exponent field q + 1023 built from the low bits).
    fn pow2(self, y: Self::V) -> Self::V;
    /// `f(self)` as a call of its own, compiled for this instruction set (its `#[target_feature]`,
    /// never inlined into the caller): a large computation used at several places of a kernel
    /// (a 6-DOF model's derivative at every integrator stage) is then compiled once per
    /// instruction set instead of once per place.
    fn outline<R, F: FnOnce(Self) -> R>(self, f: F) -> R;
}

/// What every target has: 4 lanes as arrays in plain loops (autovectorised to the build's
/// instruction set, e.g. SSE2 pairs), no FMA.
#[derive(Clone, Copy, Debug)]
pub struct Baseline(pub(super) ());

macro_rules! each {
    (|$i:ident| $e:expr) => {{
        let mut out = [0.0f64; 4];
        for $i in 0..4 {
            out[$i] = $e;
        }
        out
    }};
}
macro_rules! each_mask {
    (|$i:ident| $e:expr) => {{
        let mut out = [false; 4];
        for $i in 0..4 {
            out[$i] = $e;
        }
        out
    }};
}

impl Isa for Baseline {
    const W: usize = 4;
    const FMA: bool = false;
    type V = [f64; 4];
    type M = [bool; 4];

    #[inline(always)]
    fn outline<R, F: FnOnce(Self) -> R>(self, f: F) -> R {
        outlined(self, f)
    }

    #[inline(always)]
    fn splat(self, v: f64) -> [f64; 4] {
        [v; 4]
    }
    #[inline(always)]
    fn load(self, s: &[f64]) -> [f64; 4] {
        [s[0], s[1], s[2], s[3]]
    }
    #[inline(always)]
    fn store(self, v: [f64; 4], out: &mut [f64; 8]) {
        out[..4].copy_from_slice(&v);
    }
    #[inline(always)]
    fn add(self, a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
        each!(|i| a[i] + b[i])
    }
    #[inline(always)]
    fn sub(self, a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
        each!(|i| a[i] - b[i])
    }
    #[inline(always)]
    fn mul(self, a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
        each!(|i| a[i] * b[i])
    }
    #[inline(always)]
    fn sqrt(self, a: [f64; 4]) -> [f64; 4] {
        each!(|i| a[i].sqrt())
    }
    #[inline(always)]
    fn div(self, a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
        each!(|i| a[i] / b[i])
    }
    #[inline(always)]
    fn mul_add(self, a: [f64; 4], b: [f64; 4], c: [f64; 4]) -> [f64; 4] {
        each!(|i| a[i] * b[i] + c[i])
    }
    #[inline(always)]
    fn xor(self, a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
        each!(|i| f64::from_bits(a[i].to_bits() ^ b[i].to_bits()))
    }
    #[inline(always)]
    fn abs(self, a: [f64; 4]) -> [f64; 4] {
        each!(|i| a[i].abs())
    }
    #[inline(always)]
    fn lt(self, a: [f64; 4], b: [f64; 4]) -> [bool; 4] {
        each_mask!(|i| a[i] < b[i])
    }
    #[inline(always)]
    fn le(self, a: [f64; 4], b: [f64; 4]) -> [bool; 4] {
        each_mask!(|i| a[i] <= b[i])
    }
    #[inline(always)]
    fn select(self, m: [bool; 4], a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
        each!(|i| if m[i] { a[i] } else { b[i] })
    }
    #[inline(always)]
    fn any(self, m: [bool; 4]) -> bool {
        m[0] | m[1] | m[2] | m[3]
    }
    #[inline(always)]
    fn not(self, m: [bool; 4]) -> [bool; 4] {
        m.map(|b| !b)
    }
    #[inline(always)]
    fn and(self, a: [bool; 4], b: [bool; 4]) -> [bool; 4] {
        each_mask!(|i| a[i] & b[i])
    }
    #[inline(always)]
    fn or(self, a: [bool; 4], b: [bool; 4]) -> [bool; 4] {
        each_mask!(|i| a[i] | b[i])
    }
    #[inline(always)]
    fn reduce_sum(self, v: [f64; 4]) -> f64 {
        (v[0] + v[2]) + (v[1] + v[3])
    }
    #[inline(always)]
    fn quadrant(self, y: [f64; 4]) -> ([bool; 4], [f64; 4], [f64; 4]) {
        let b = y.map(f64::to_bits);
        let odd = each_mask!(|i| b[i] & 1 == 1);
        let s = each!(|i| f64::from_bits((b[i] & 2) << 62));
        let c = each!(|i| f64::from_bits(((b[i] ^ (b[i] << 1)) & 2) << 62));
        (odd, s, c)
    }
    #[inline(always)]
    fn pow2(self, y: [f64; 4]) -> [f64; 4] {
        each!(|i| f64::from_bits((y[i].to_bits() << 52).wrapping_add(POW2_BIAS)))
    }
}

/// 1023 << 52: the exponent bias in place ([`Isa::pow2`]).
const POW2_BIAS: u64 = 1023 << 52;

#[cfg(target_arch = "x86_64")]
pub use x86::{Avx2, Avx512};

/// [`Isa::outline`] of [`Baseline`].
#[inline(never)]
fn outlined<R, F: FnOnce(Baseline) -> R>(isa: Baseline, f: F) -> R {
    f(isa)
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::Isa;
    use std::arch::x86_64::*;

    /// [`Isa::outline`] of [`Avx2`].
    #[target_feature(enable = "avx2,fma")]
    #[inline(never)]
    unsafe fn outlined_avx2<R, F: FnOnce(Avx2) -> R>(isa: Avx2, f: F) -> R {
        f(isa)
    }

    /// [`Isa::outline`] of [`Avx512`].
    #[target_feature(enable = "avx512f,avx2,fma")]
    #[inline(never)]
    unsafe fn outlined_avx512<R, F: FnOnce(Avx512) -> R>(isa: Avx512, f: F) -> R {
        f(isa)
    }

    /// AVX2 with FMA (x86-64-v3): 4 lanes in a `__m256d`.
    #[derive(Clone, Copy, Debug)]
    pub struct Avx2(pub(in crate::lanes) ());

    /// AVX-512F (x86-64-v4): 8 lanes in a `__m512d`, conditions in a `__mmask8`.
    #[derive(Clone, Copy, Debug)]
    pub struct Avx512(pub(in crate::lanes) ());

    // SAFETY (every `unsafe` block below): a token of the type exists only after `dispatch`
    // checked that the CPU has the instruction set (`SimdLevel::capped`), and the operations run
    // inlined into that instruction set's `#[target_feature]` wrapper.
    impl Isa for Avx2 {
        const W: usize = 4;
        const FMA: bool = true;
        type V = __m256d;
        type M = __m256d;

        #[inline(always)]
        fn outline<R, F: FnOnce(Self) -> R>(self, f: F) -> R {
            unsafe { outlined_avx2(self, f) }
        }

        #[inline(always)]
        fn splat(self, v: f64) -> __m256d {
            unsafe { _mm256_set1_pd(v) }
        }
        #[inline(always)]
        fn load(self, s: &[f64]) -> __m256d {
            let s = &s[..4];
            unsafe { _mm256_loadu_pd(s.as_ptr()) }
        }
        #[inline(always)]
        fn store(self, v: __m256d, out: &mut [f64; 8]) {
            unsafe { _mm256_storeu_pd(out.as_mut_ptr(), v) }
        }
        #[inline(always)]
        fn add(self, a: __m256d, b: __m256d) -> __m256d {
            unsafe { _mm256_add_pd(a, b) }
        }
        #[inline(always)]
        fn sub(self, a: __m256d, b: __m256d) -> __m256d {
            unsafe { _mm256_sub_pd(a, b) }
        }
        #[inline(always)]
        fn mul(self, a: __m256d, b: __m256d) -> __m256d {
            unsafe { _mm256_mul_pd(a, b) }
        }
        #[inline(always)]
        fn sqrt(self, a: __m256d) -> __m256d {
            unsafe { _mm256_sqrt_pd(a) }
        }
        #[inline(always)]
        fn div(self, a: __m256d, b: __m256d) -> __m256d {
            unsafe { _mm256_div_pd(a, b) }
        }
        #[inline(always)]
        fn mul_add(self, a: __m256d, b: __m256d, c: __m256d) -> __m256d {
            unsafe { _mm256_fmadd_pd(a, b, c) }
        }
        #[inline(always)]
        fn xor(self, a: __m256d, b: __m256d) -> __m256d {
            unsafe { _mm256_xor_pd(a, b) }
        }
        #[inline(always)]
        fn abs(self, a: __m256d) -> __m256d {
            unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), a) }
        }
        #[inline(always)]
        fn lt(self, a: __m256d, b: __m256d) -> __m256d {
            unsafe { _mm256_cmp_pd::<_CMP_LT_OQ>(a, b) }
        }
        #[inline(always)]
        fn le(self, a: __m256d, b: __m256d) -> __m256d {
            unsafe { _mm256_cmp_pd::<_CMP_LE_OQ>(a, b) }
        }
        #[inline(always)]
        fn select(self, m: __m256d, a: __m256d, b: __m256d) -> __m256d {
            unsafe { _mm256_blendv_pd(b, a, m) }
        }
        #[inline(always)]
        fn any(self, m: __m256d) -> bool {
            unsafe { _mm256_movemask_pd(m) != 0 }
        }
        #[inline(always)]
        fn not(self, m: __m256d) -> __m256d {
            unsafe { _mm256_xor_pd(m, _mm256_castsi256_pd(_mm256_set1_epi64x(-1))) }
        }
        #[inline(always)]
        fn and(self, a: __m256d, b: __m256d) -> __m256d {
            unsafe { _mm256_and_pd(a, b) }
        }
        #[inline(always)]
        fn or(self, a: __m256d, b: __m256d) -> __m256d {
            unsafe { _mm256_or_pd(a, b) }
        }
        #[inline(always)]
        fn reduce_sum(self, v: __m256d) -> f64 {
            unsafe {
                let s = _mm_add_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd::<1>(v));
                _mm_cvtsd_f64(s) + _mm_cvtsd_f64(_mm_unpackhi_pd(s, s))
            }
        }
        #[inline(always)]
        fn quadrant(self, y: __m256d) -> (__m256d, __m256d, __m256d) {
            unsafe {
                let b = _mm256_castpd_si256(y);
                let (one, two) = (_mm256_set1_epi64x(1), _mm256_set1_epi64x(2));
                let odd = _mm256_castsi256_pd(_mm256_cmpeq_epi64(_mm256_and_si256(b, one), one));
                let s = _mm256_slli_epi64::<62>(_mm256_and_si256(b, two));
                let c = _mm256_slli_epi64::<62>(_mm256_and_si256(_mm256_xor_si256(b, _mm256_slli_epi64::<1>(b)), two));
                (odd, _mm256_castsi256_pd(s), _mm256_castsi256_pd(c))
            }
        }
        #[inline(always)]
        fn pow2(self, y: __m256d) -> __m256d {
            unsafe {
                let b = _mm256_slli_epi64::<52>(_mm256_castpd_si256(y));
                _mm256_castsi256_pd(_mm256_add_epi64(b, _mm256_set1_epi64x(super::POW2_BIAS as i64)))
            }
        }
    }

    impl Isa for Avx512 {
        const W: usize = 8;
        const FMA: bool = true;
        type V = __m512d;
        type M = __mmask8;

        #[inline(always)]
        fn outline<R, F: FnOnce(Self) -> R>(self, f: F) -> R {
            unsafe { outlined_avx512(self, f) }
        }

        #[inline(always)]
        fn splat(self, v: f64) -> __m512d {
            unsafe { _mm512_set1_pd(v) }
        }
        #[inline(always)]
        fn load(self, s: &[f64]) -> __m512d {
            let s = &s[..8];
            unsafe { _mm512_loadu_pd(s.as_ptr()) }
        }
        #[inline(always)]
        fn store(self, v: __m512d, out: &mut [f64; 8]) {
            unsafe { _mm512_storeu_pd(out.as_mut_ptr(), v) }
        }
        #[inline(always)]
        fn add(self, a: __m512d, b: __m512d) -> __m512d {
            unsafe { _mm512_add_pd(a, b) }
        }
        #[inline(always)]
        fn sub(self, a: __m512d, b: __m512d) -> __m512d {
            unsafe { _mm512_sub_pd(a, b) }
        }
        #[inline(always)]
        fn mul(self, a: __m512d, b: __m512d) -> __m512d {
            unsafe { _mm512_mul_pd(a, b) }
        }
        #[inline(always)]
        fn sqrt(self, a: __m512d) -> __m512d {
            unsafe { _mm512_sqrt_pd(a) }
        }
        #[inline(always)]
        fn div(self, a: __m512d, b: __m512d) -> __m512d {
            unsafe { _mm512_div_pd(a, b) }
        }
        #[inline(always)]
        fn mul_add(self, a: __m512d, b: __m512d, c: __m512d) -> __m512d {
            unsafe { _mm512_fmadd_pd(a, b, c) }
        }
        #[inline(always)]
        fn xor(self, a: __m512d, b: __m512d) -> __m512d {
            unsafe { _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(a), _mm512_castpd_si512(b))) }
        }
        #[inline(always)]
        fn abs(self, a: __m512d) -> __m512d {
            unsafe { _mm512_abs_pd(a) }
        }
        #[inline(always)]
        fn lt(self, a: __m512d, b: __m512d) -> __mmask8 {
            unsafe { _mm512_cmp_pd_mask::<_CMP_LT_OQ>(a, b) }
        }
        #[inline(always)]
        fn le(self, a: __m512d, b: __m512d) -> __mmask8 {
            unsafe { _mm512_cmp_pd_mask::<_CMP_LE_OQ>(a, b) }
        }
        #[inline(always)]
        fn select(self, m: __mmask8, a: __m512d, b: __m512d) -> __m512d {
            unsafe { _mm512_mask_blend_pd(m, b, a) }
        }
        #[inline(always)]
        fn any(self, m: __mmask8) -> bool {
            m != 0
        }
        #[inline(always)]
        fn not(self, m: __mmask8) -> __mmask8 {
            !m
        }
        #[inline(always)]
        fn and(self, a: __mmask8, b: __mmask8) -> __mmask8 {
            a & b
        }
        #[inline(always)]
        fn or(self, a: __mmask8, b: __mmask8) -> __mmask8 {
            a | b
        }
        #[inline(always)]
        fn reduce_sum(self, v: __m512d) -> f64 {
            unsafe {
                let h = _mm256_add_pd(_mm512_castpd512_pd256(v), _mm512_extractf64x4_pd::<1>(v));
                let s = _mm_add_pd(_mm256_castpd256_pd128(h), _mm256_extractf128_pd::<1>(h));
                _mm_cvtsd_f64(s) + _mm_cvtsd_f64(_mm_unpackhi_pd(s, s))
            }
        }
        #[inline(always)]
        fn quadrant(self, y: __m512d) -> (__mmask8, __m512d, __m512d) {
            unsafe {
                let b = _mm512_castpd_si512(y);
                let (one, two) = (_mm512_set1_epi64(1), _mm512_set1_epi64(2));
                let odd = _mm512_test_epi64_mask(b, one);
                let s = _mm512_slli_epi64::<62>(_mm512_and_si512(b, two));
                let c = _mm512_slli_epi64::<62>(_mm512_and_si512(_mm512_xor_si512(b, _mm512_slli_epi64::<1>(b)), two));
                (odd, _mm512_castsi512_pd(s), _mm512_castsi512_pd(c))
            }
        }
        #[inline(always)]
        fn pow2(self, y: __m512d) -> __m512d {
            unsafe {
                let b = _mm512_slli_epi64::<52>(_mm512_castpd_si512(y));
                _mm512_castsi512_pd(_mm512_add_epi64(b, _mm512_set1_epi64(super::POW2_BIAS as i64)))
            }
        }
    }
}
