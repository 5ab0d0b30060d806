//! A branch-free `sin_cos` for `f64` arrays, used by generated code to evaluate the sines and
//! cosines of all joint angles in one call.
//!
//! The argument is reduced by π/32: x = n·π/32 + r with |r| ≤ π/64, in three Cody–Waite parts.
//! Short polynomials give sin r and cos r − 1, and a 64-entry table gives S = sin(nπ/32) and
//! C = cos(nπ/32) correctly rounded, so that
//!
//! ```text
//! sin x = S + (S·(cos r − 1) + C·sin r)      cos x = C + (C·(cos r − 1) − S·sin r)
//! ```
//!
//! with the correctly rounded table value as the dominant term. The table has exact zeros and
//! ones at the multiples of π/2, so near every zero of sin or cos the result is ±sin r and keeps
//! its relative accuracy (sin x = sin r for |x| < π/64).
//!
//! Measured against the library `sin_cos` for |x| < 2¹⁹ (≈ 5·10⁵ rad): absolute error at most
//! 2⁻⁵³, and at most 2 ulp (about one result in 4000 or fewer is 2 ulp off: those smaller than
//! the table value they are computed from); for |x| < 10⁻³ at most 1 ulp. Next to a multiple
//! kπ/2 the result stays within a few ulp of the tiny sin or cos for |k| ≤ 6400; for larger k it
//! drifts to some tens of ulp when |x − kπ/2| < 10⁻¹⁵ (the 113 bits of π/32 run out; the
//! absolute error there is below 10⁻³²). Larger or non-finite arguments take the scalar path.
//!
//! No branches in the per-element code, so LLVM vectorises it: SSE2 pairs, the table look-up as
//! two loads per pair and table. sin(−0) gives +0.

use crate::Real;

/// What the kernel needs of an element type (`f64`, `f32`): its reduction constants, the
/// polynomials' coefficients and the table of sin(kπ/32), cos(kπ/32). The constants are the
/// element type's own values, written as `f64` (each converts exactly through
/// [`Real::from_f64`]), so that the stages below are written once for both and for the lane
/// scalars over them.
pub(crate) trait Element: Real {
    /// 32/π, rounded to the element type.
    const INV_STEP: f64;
    /// π/32 in Cody–Waite parts: all but the last short enough that n·part is exact for every
    /// n below [`LIMIT`](Self::LIMIT)·32/π, the last the rest rounded.
    const STEP: &'static [f64];
    /// 1.5·2^(mantissa bits): adding and subtracting it rounds to the nearest integer, and the
    /// low bits of the sum are n in two's complement.
    const ROUND: f64;
    /// Below it the first two reduction products are exact.
    const LIMIT: f64;
    /// The coefficients of sin r (see [`S1`], [`S2`], [`S3`]), rounded to the element type.
    const SIN: [f64; 3];
    /// The coefficients of cos r − 1 (see [`C1`], [`C2`], [`C3`]), rounded to the element type.
    const COS: [f64; 3];
    /// `[sin(nπ/32), cos(nπ/32)]` for n mod 64 from the low bits of `t` ([`rounded`]).
    fn table(t: Self) -> [Self; 2];
    /// Whether the kernel covers `x`: |x| < [`LIMIT`](Self::LIMIT), not NaN.
    fn in_range(x: Self) -> bool;
}

impl Element for f64 {
    const INV_STEP: f64 = INV_STEP;
    const STEP: &'static [f64] = &[STEP_1, STEP_2, STEP_3];
    const ROUND: f64 = ROUND;
    const LIMIT: f64 = LIMIT;
    const SIN: [f64; 3] = [S1, S2, S3];
    const COS: [f64; 3] = [C1, C2, C3];
    #[inline(always)]
    fn table(t: f64) -> [f64; 2] {
        TABLE.0[(t.to_bits() & 63) as usize]
    }
    #[inline(always)]
    fn in_range(x: f64) -> bool {
        x.abs() < Self::LIMIT
    }
}

impl Element for f32 {
    /// 32/π rounded to `f32`.
    const INV_STEP: f64 = 10.185_915_946_960_45;
    /// π/32 in four parts, of 10, 10, 10 and 24 bits: n·part exact for |n| < 2¹⁴ (|x| < 2¹⁰
    /// gives |n| < 10 431); the sum is π/32 to within 8·10⁻²⁰, so the remainder's error stays
    /// below 10⁻¹⁵ (three parts left 3·10⁻¹⁶ per unit of n: tens of ulp next to kπ/2).
    const STEP: &'static [f64] = &[
        0.098_144_531_25,
        3.024_935_722_351_074_2e-5,
        -1.018_634_065_985_679_6e-8,
        3.798_187_892_672_944e-12,
    ];
    /// 1.5·2²³.
    const ROUND: f64 = 12_582_912.0;
    /// 2¹⁰.
    const LIMIT: f64 = 1024.0;
    const SIN: [f64; 3] = [
        -0.166_666_671_633_720_4,
        0.008_333_333_767_950_535,
        -0.000_198_399_939_108_639_96,
    ];
    const COS: [f64; 3] = [
        0.041_666_667_908_430_1,
        -0.001_388_888_922_519_981_9,
        2.480_015_791_661_571_7e-5,
    ];
    #[inline(always)]
    fn table(t: f32) -> [f32; 2] {
        TABLE_F32.0[(t.to_bits() & 63) as usize]
    }
    #[inline(always)]
    fn in_range(x: f32) -> bool {
        x.abs() < Self::LIMIT as f32
    }
}

/// 32/π, correctly rounded.
const INV_STEP: f64 = 10.185_916_357_881_302;
/// π/32 in three parts: the first two have 30 significant bits, so n·STEP_1 and n·STEP_2 are
/// exact for |n| < 2²³ (|x| < 2¹⁹ gives |n| < 5.4·10⁶); the third is the rest rounded. The sum
/// is π/32 to within 3·10⁻³⁷.
const STEP_1: f64 = 0.098_174_770_479_090_51;
const STEP_2: f64 = -5.440_947_307_500_457e-11;
const STEP_3: f64 = -2.189_646_498_806_206_2e-20;
/// 1.5·2⁵²: adding and subtracting it rounds to the nearest integer, and the low bits of the
/// sum are n in two's complement.
const ROUND: f64 = 6_755_399_441_055_744.0;
/// 2¹⁹: below it |n| < 2²³, so the first two reduction products are exact.
const LIMIT: f64 = 524_288.0;
/// Lanes per range check of the library fallback. Where a check's branch rejoins, each lane's
/// sin and cos become a φ-node, and LLVM's SLP vectoriser sizes a group of φ-nodes by their
/// number, not by the preferred vector width: one check over all K lanes gave 2K of them, and
/// on AVX-512 targets (`-C target-cpu=native` on such CPUs) 512-bit instructions, and a single
/// 512-bit instruction among scalar FMAs slows them all down. In groups of 4 lanes (8 values
/// per join) no 512-bit instruction appears in any generated function of the UR5, xArm7 and
/// Panda, and the other builds are not slower (groups of 2 are). The measurements are in
/// docs/benchmarks.md ("Build flags", "The sine/cosine kernel").
const FALLBACK_LANES: usize = 4;

/// sin r ≈ r + r·z·(S1 + z·S2 + z²·S3), z = r², minimax (Remez) for the relative error on
/// |r| ≤ π/64: below 9·10⁻¹⁹ with these rounded coefficients, so below 5·10⁻²⁰ absolute (the
/// Taylor coefficients would give 9·10⁻¹⁷ relative).
const S1: f64 = -1.666_666_666_666_595_8e-1;
const S2: f64 = 8.333_333_315_517_548e-3;
const S3: f64 = -1.983_999_436_694_527_3e-4;
/// cos r − 1 ≈ z·(−1/2 + z·C1 + z²·(C2 + z·C3)), minimax (Remez, −1/2 fixed) for the absolute
/// error on |r| ≤ π/64: below 1.1·10⁻²² with these rounded coefficients.
const C1: f64 = 4.166_666_666_666_547e-2;
const C2: f64 = -1.388_888_886_545_347_1e-3;
const C3: f64 = 2.480_015_878_764_217_4e-5;

/// sin(kπ/32) for k = 0..=16, correctly rounded: evaluated with 300-bit arithmetic (mpmath),
/// each at least 2⁻⁴⁰ ulp away from a rounding boundary, so its rounding to nearest is the
/// rounding of the exact value. The test `table_is_correctly_rounded` checks every table entry
/// against a double-double Taylor series and against the library `sin` and `cos`.
const SIN_K: [f64; 17] = [
    0.0,
    0.098_017_140_329_560_6,
    0.195_090_322_016_128_28,
    0.290_284_677_254_462_4,
    0.382_683_432_365_089_8,
    0.471_396_736_825_997_64,
    0.555_570_233_019_602_2,
    0.634_393_284_163_645_5,
    core::f64::consts::FRAC_1_SQRT_2,
    0.773_010_453_362_737,
    0.831_469_612_302_545_2,
    0.881_921_264_348_355,
    0.923_879_532_511_286_7,
    0.956_940_335_732_208_8,
    0.980_785_280_403_230_4,
    0.995_184_726_672_196_9,
    1.0,
];

/// sin(kπ/32) for any k, by symmetry from [`SIN_K`].
const fn sin_k(k: usize) -> f64 {
    let k = k % 64;
    if k <= 16 {
        SIN_K[k]
    } else if k <= 32 {
        SIN_K[32 - k]
    } else if k <= 48 {
        -SIN_K[k - 32]
    } else {
        -SIN_K[64 - k]
    }
}

/// `[sin(kπ/32), cos(kπ/32)]` for k = 0..64: 1 KiB, aligned to cache lines. Pairs, so that a
/// lane's two entries are one 16-byte load: with split arrays LLVM turns the lookups into
/// gather instructions on AVX-512 targets (`-C target-cpu=native` on such CPUs), which are
/// slower there (docs/benchmarks.md, "The sine/cosine kernel").
#[repr(C, align(64))]
struct Table([[f64; 2]; 64]);

static TABLE: Table = {
    let mut t = Table([[0.0; 2]; 64]);
    let mut k = 0;
    while k < 64 {
        t.0[k] = [sin_k(k), sin_k(k + 16)];
        k += 1;
    }
    t
};

/// [`TABLE`] rounded to `f32` (512 bytes): the `f64` values are correctly rounded and none is
/// near an `f32` rounding boundary, so these are sin(kπ/32), cos(kπ/32) correctly rounded to
/// `f32` (`table_is_correctly_rounded` checks it).
#[repr(C, align(64))]
struct TableF32([[f32; 2]; 64]);

static TABLE_F32: TableF32 = {
    let mut t = TableF32([[0.0; 2]; 64]);
    let mut k = 0;
    while k < 64 {
        t.0[k] = [sin_k(k) as f32, sin_k(k + 16) as f32];
        k += 1;
    }
    t
};

/// Runs `f` for every lane `0..K`: the even part as a loop LLVM vectorises in pairs, then the
/// odd last lane. (LLVM leaves a loop scalar when its trip count is odd and below 16, so a plain
/// `0..K` would not vectorise for K = 5, 7 or 9.)
#[inline(always)]
fn each_lane<const K: usize>(mut f: impl FnMut(usize)) {
    for l in 0..K - K % 2 {
        f(l);
    }
    if K % 2 == 1 {
        f(K - 1);
    }
}

/// Sines and cosines of every element of `x` (`f64` or `f32`).
///
/// Each stage runs over all lanes before the next, so that the chains of the lanes are
/// interleaved and their latencies overlap. The multiply-adds are [`Real::mul_add`]: FMA
/// instructions where the target has them (faster: docs/benchmarks.md, "The sine/cosine
/// kernel"), bit-identical to the unfused expressions elsewhere.
#[inline(always)]
pub(crate) fn sin_cos_array<E: Element, const K: usize>(x: [E; K]) -> ([E; K], [E; K]) {
    let mut s = [E::zero(); K];
    let mut c = [E::zero(); K];
    let mut r = [E::zero(); K];
    each_lane::<K>(|l| {
        let t = rounded::<E, E>(x[l]);
        [s[l], c[l]] = E::table(t);
        r[l] = remainder::<E, E>(x[l], t);
    });
    let mut sin = [E::zero(); K];
    let mut cos = [E::zero(); K];
    each_lane::<K>(|l| (sin[l], cos[l]) = combine::<E, E>(r[l], s[l], c[l]));
    // Rare: a huge or non-finite angle gets the scalar library function, checked per group of
    // `FALLBACK_LANES` lanes (see there). `|` rather than `any`: vector compares instead of a
    // branch per element.
    let mut first = 0;
    while first < K {
        let lanes = first..K.min(first + FALLBACK_LANES);
        let mut outside = false;
        for l in lanes.clone() {
            outside |= !E::in_range(x[l]);
        }
        if outside {
            for l in lanes {
                if !E::in_range(x[l]) {
                    (sin[l], cos[l]) = x[l].sin_cos();
                }
            }
        }
        first += FALLBACK_LANES;
    }
    (sin, cos)
}

/// [`sin_cos_array`] on the `L` lanes of each of the vectors `x` (a lane scalar over `E`),
/// lane for lane the same operations, so the same bits: each stage over all `K` vectors before
/// the next (their chains interleaved), the table looked up lane by lane, and one range check
/// over every lane of every vector.
#[inline(always)]
pub(crate) fn sin_cos_lanes<E, V, const L: usize, const K: usize>(x: [V; K]) -> ([V; K], [V; K])
where
    E: Element,
    V: Real + Into<[E; L]> + From<[E; L]>,
{
    let mut sin = [V::zero(); K];
    let mut cos = [V::zero(); K];
    let mut t = [V::zero(); K];
    for k in 0..K {
        t[k] = rounded::<E, V>(x[k]);
    }
    let mut r = [V::zero(); K];
    for k in 0..K {
        r[k] = remainder::<E, V>(x[k], t[k]);
    }
    for k in 0..K {
        let (mut s, mut c) = ([E::zero(); L], [E::zero(); L]);
        let tk: [E; L] = t[k].into();
        for l in 0..L {
            [s[l], c[l]] = E::table(tk[l]);
        }
        (sin[k], cos[k]) = combine::<E, V>(r[k], V::from(s), V::from(c));
    }
    let mut outside = false;
    for xk in x {
        let xk: [E; L] = xk.into();
        for v in xk {
            outside |= !E::in_range(v);
        }
    }
    if outside {
        for k in 0..K {
            let xk: [E; L] = x[k].into();
            let (mut s, mut c): ([E; L], [E; L]) = (sin[k].into(), cos[k].into());
            for l in 0..L {
                if !E::in_range(xk[l]) {
                    (s[l], c[l]) = xk[l].sin_cos();
                }
            }
            (sin[k], cos[k]) = (V::from(s), V::from(c));
        }
    }
    (sin, cos)
}

/// `t = x · 32/π + ROUND`: `t − ROUND` is n = round(x · 32/π), and the low bits of `t` are n.
/// `V` is `E` or a lane scalar over it; the constants are `E`'s.
#[inline(always)]
fn rounded<E: Element, V: Real>(x: V) -> V {
    x.mul_add(V::from_f64(E::INV_STEP), V::from_f64(E::ROUND))
}

/// r = x − n·π/32 (|r| ≤ π/64) in [`Element::STEP`]'s Cody–Waite parts, n from `t`
/// ([`rounded`]).
#[inline(always)]
fn remainder<E: Element, V: Real>(x: V, t: V) -> V {
    let n = t - V::from_f64(E::ROUND);
    let mut r = x;
    for &part in E::STEP {
        r = (-n).mul_add(V::from_f64(part), r);
    }
    r
}

/// sin x and cos x from r ([`remainder`]) and the table's `s`, `c` ([`Element::table`]).
#[inline(always)]
fn combine<E: Element, V: Real>(r: V, s: V, c: V) -> (V, V) {
    let k = V::from_f64;
    let ([s1, s2, s3], [c1, c2, c3]) = (E::SIN, E::COS);
    let z = r * r;
    // z² splits each polynomial in two halves evaluated side by side: a shorter chain.
    let z2 = z * z;
    let sin_r = (r * z).mul_add(z2.mul_add(k(s3), z.mul_add(k(s2), k(s1))), r);
    let cos_r_m1 = z * z2.mul_add(z.mul_add(k(c3), k(c2)), z.mul_add(k(c1), k(-0.5)));
    // sin(a + r) = sin a + (sin a (cos r − 1) + cos a sin r), cos likewise.
    (
        s + s.mul_add(cos_r_m1, c * sin_r),
        c + c.mul_add(cos_r_m1, -(s * sin_r)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The next value of a 64-bit LCG, as a uniform number in [0, 1).
    fn uniform(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn matches_the_library_sin_cos() {
        let mut state = 0x1234_5678_u64;
        let mut worst = 0.0f64;
        let mut xs = [0.0; 64];
        for round in 0..2000 {
            for x in xs.iter_mut() {
                let u = uniform(&mut state);
                let scale = [1.0, 4.0, 100.0, 1e4][round % 4];
                *x = (2.0 * u - 1.0) * scale;
            }
            let (s, c) = sin_cos_array(xs);
            for k in 0..64 {
                let (es, ec) = Real::sin_cos(xs[k]);
                worst = worst.max((s[k] - es).abs()).max((c[k] - ec).abs());
            }
        }
        assert!(worst < 4e-16, "worst absolute error {worst:e}");
        // Exact quadrant boundaries and the fallback path.
        let (s, c) = sin_cos_array([0.0, core::f64::consts::FRAC_PI_2, 1e7, f64::NAN]);
        assert_eq!((s[0], c[0]), (0.0, 1.0));
        assert!((s[1] - 1.0).abs() < 1e-16 && c[1].abs() < 1e-16);
        assert_eq!(s[2], Real::sin_cos(1e7).0);
        assert!(s[3].is_nan() && c[3].is_nan());
    }

    /// Distance in representable doubles.
    fn ulps(a: f64, b: f64) -> u64 {
        let key = |v: f64| {
            let i = v.to_bits() as i64;
            if i < 0 {
                i64::MIN - i
            } else {
                i
            }
        };
        (key(a) - key(b)).unsigned_abs()
    }

    #[test]
    fn reduction_constants() {
        // n·STEP_1 and n·STEP_2 exact for |n| < 2²³: at most 30 significant bits.
        assert_eq!(STEP_1.to_bits() & ((1 << 23) - 1), 0);
        assert_eq!(STEP_2.to_bits() & ((1 << 23) - 1), 0);
        assert_eq!(STEP_1 + STEP_2, core::f64::consts::PI / 32.0);
        assert!(STEP_3.abs() < 1e-19);
        assert_eq!(INV_STEP, 32.0 / core::f64::consts::PI);
        assert!(LIMIT * INV_STEP < (1u64 << 23) as f64);
    }

    /// Double-double arithmetic (Dekker, no FMA needed), for a reference good to ~10⁻³⁰.
    #[derive(Clone, Copy)]
    struct Dd(f64, f64);

    fn two_sum(a: f64, b: f64) -> Dd {
        let s = a + b;
        let v = s - a;
        Dd(s, (a - (s - v)) + (b - v))
    }

    fn split(a: f64) -> (f64, f64) {
        let t = 134_217_729.0 * a; // 2²⁷ + 1
        let hi = t - (t - a);
        (hi, a - hi)
    }

    fn two_prod(a: f64, b: f64) -> Dd {
        let p = a * b;
        let ((ah, al), (bh, bl)) = (split(a), split(b));
        Dd(p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
    }

    impl Dd {
        fn add(self, o: Dd) -> Dd {
            let s = two_sum(self.0, o.0);
            let e = s.1 + self.1 + o.1;
            two_sum(s.0, e)
        }
        fn mul(self, o: Dd) -> Dd {
            let p = two_prod(self.0, o.0);
            two_sum(p.0, p.1 + (self.0 * o.1 + self.1 * o.0))
        }
        fn div(self, d: f64) -> Dd {
            let q = self.0 / d;
            let r = self.add(Dd(-two_prod(q, d).0, -two_prod(q, d).1));
            two_sum(q, r.0 / d)
        }
    }

    /// (sin a, cos a) by Taylor series in double-double, for 0 ≤ a ≤ 2π.
    fn sin_cos_dd(a: Dd) -> (Dd, Dd) {
        let a2 = a.mul(a);
        let (mut s, mut ts) = (a, a);
        let (mut c, mut tc) = (Dd(1.0, 0.0), Dd(1.0, 0.0));
        for n in 1..40 {
            let n = n as f64;
            ts = ts.mul(a2).div(-(2.0 * n) * (2.0 * n + 1.0));
            tc = tc.mul(a2).div(-(2.0 * n - 1.0) * (2.0 * n));
            s = s.add(ts);
            c = c.add(tc);
        }
        (s, c)
    }

    #[test]
    fn table_is_correctly_rounded() {
        // π as a double-double: f64 π and sin(f64 π) = π − f64 π to double precision.
        let pi = Dd(core::f64::consts::PI, 1.224_646_799_147_353_2e-16);
        for k in 0..64 {
            let [s, c] = TABLE.0[k];
            match k {
                0 => assert_eq!((s, c), (0.0, 1.0)),
                16 => assert_eq!((s, c), (1.0, 0.0)),
                32 => assert_eq!((s, c), (0.0, -1.0)),
                48 => assert_eq!((s, c), (-1.0, 0.0)),
                _ => {
                    // Within half an ulp of sin(kπ/32) to double-double accuracy.
                    let (es, ec) = sin_cos_dd(pi.mul(Dd(k as f64 / 32.0, 0.0)));
                    for (t, e, what) in [(s, es, "sin"), (c, ec, "cos")] {
                        let off = ((t - e.0) - e.1).abs();
                        let half_ulp = 0.5 * (f64::from_bits(t.abs().to_bits() + 1) - t.abs());
                        assert!(off < half_ulp * (1.0 - 1e-6), "{what}({k}π/32) = {t:e}");
                    }
                    // And equal or adjacent to the library sin and cos of the argument split as
                    // h + d, h = k·STEP_1 exact, |d| < 4·10⁻⁹: sin(h + d) from sin h, cos h.
                    let kf = k as f64;
                    let h = kf * STEP_1;
                    let d = kf * STEP_2 + kf * STEP_3;
                    let (sh, ch) = Real::sin_cos(h);
                    let ls = sh + (ch * d - sh * (0.5 * d * d));
                    let lc = ch - (sh * d + ch * (0.5 * d * d));
                    assert!(ulps(s, ls) <= 1, "sin({k}π/32) = {s:e}, library {ls:e}");
                    assert!(ulps(c, lc) <= 1, "cos({k}π/32) = {c:e}, library {lc:e}");
                }
            }
        }
    }

    #[test]
    fn small_arguments_keep_relative_accuracy() {
        // Here n = 0, S = 0, C = 1: sin x = sin r with r = x exactly.
        let mut state = 0x9e37_79b9_u64;
        let mut worst = (0, 0);
        let mut xs = [0.0; 16];
        for round in 0..4000 {
            for x in xs.iter_mut() {
                let u = uniform(&mut state);
                // Alternately uniform in (−10⁻³, 10⁻³) and log-uniform down to 10⁻³⁰⁰.
                *x = if round % 2 == 0 {
                    (2.0 * u - 1.0) * 1e-3
                } else {
                    let v = libm::pow(10.0, -3.0 - 297.0 * u);
                    if state & (1 << 40) == 0 {
                        v
                    } else {
                        -v
                    }
                };
            }
            let (s, c) = sin_cos_array(xs);
            for k in 0..16 {
                let (es, ec) = Real::sin_cos(xs[k]);
                worst.0 = worst.0.max(ulps(s[k], es));
                worst.1 = worst.1.max(ulps(c[k], ec));
            }
        }
        assert!(
            worst.0 <= 1 && worst.1 <= 1,
            "worst ulps (sin, cos) {worst:?}"
        );
    }

    #[test]
    fn near_multiples_of_half_pi_keep_relative_accuracy() {
        // The doubles nearest kπ/2 and their neighbours: there sin or cos is tiny and the table
        // value S or C is exactly 0.
        let mut worst = 0;
        for k in -64..=64 {
            let x0 = k as f64 * core::f64::consts::FRAC_PI_2;
            let mut xs = [0.0; 7];
            for (d, x) in xs.iter_mut().enumerate() {
                *x = f64::from_bits((x0.to_bits() as i64 + d as i64 - 3) as u64);
            }
            let (s, c) = sin_cos_array(xs);
            for d in 0..7 {
                let (es, ec) = Real::sin_cos(xs[d]);
                worst = worst.max(ulps(s[d], es)).max(ulps(c[d], ec));
            }
        }
        assert!(worst <= 4, "worst {worst} ulp");
    }

    #[test]
    fn the_fallback_covers_every_lane_group() {
        // One out-of-range angle at each position in turn: every group of FALLBACK_LANES
        // (first, middle and a short last one) takes the library path for that lane only.
        let mut x = [0.0; 9];
        for (k, v) in x.iter_mut().enumerate() {
            *v = 0.3 * k as f64 - 1.1;
        }
        for (huge, k) in [1e7, -4e15, f64::INFINITY].into_iter().cycle().zip(0..9) {
            let mut xk = x;
            xk[k] = huge;
            let (s, c) = sin_cos_array(xk);
            for l in 0..9 {
                let (es, ec) = Real::sin_cos(xk[l]);
                if xk[l].is_finite() && l == k {
                    assert_eq!((s[l], c[l]), (es, ec), "lane {l}: the library value");
                } else if l == k {
                    assert!(s[l].is_nan() && c[l].is_nan(), "lane {l}: NaN for ±∞");
                } else {
                    assert!(
                        (s[l] - es).abs() < 2e-16 && (c[l] - ec).abs() < 2e-16,
                        "lane {l}"
                    );
                }
            }
        }
    }

    #[test]
    fn every_length_and_lane_agrees_with_one_lane() {
        fn check<const K: usize>(offset: f64) {
            let mut x = [0.0; K];
            for (k, v) in x.iter_mut().enumerate() {
                *v = offset + 0.77 * k as f64 - 9.0;
            }
            if K > 3 {
                x[K / 2] = f64::INFINITY;
                x[1] = -3e6;
            }
            let (s, c) = sin_cos_array(x);
            for k in 0..K {
                let (s1, c1) = sin_cos_array([x[k]]);
                assert_eq!(s[k].to_bits(), s1[0].to_bits(), "K = {K}, lane {k}");
                assert_eq!(c[k].to_bits(), c1[0].to_bits(), "K = {K}, lane {k}");
                if x[k].is_finite() {
                    let (es, ec) = Real::sin_cos(x[k]);
                    assert!((s[k] - es).abs() < 2e-16 && (c[k] - ec).abs() < 2e-16);
                } else {
                    assert!(s[k].is_nan() && c[k].is_nan());
                }
            }
        }
        let _ = sin_cos_array([0.0; 0]);
        for offset in [0.0, 0.123, 1e3] {
            check::<1>(offset);
            check::<2>(offset);
            check::<3>(offset);
            check::<4>(offset);
            check::<5>(offset);
            check::<6>(offset);
            check::<7>(offset);
            check::<9>(offset);
            check::<16>(offset);
            check::<17>(offset);
            check::<32>(offset);
        }
    }

    /// Distance in representable `f32`s.
    fn ulps32(a: f32, b: f32) -> u32 {
        let key = |v: f32| {
            let i = v.to_bits() as i32;
            if i < 0 {
                i32::MIN - i
            } else {
                i
            }
        };
        (key(a) - key(b)).unsigned_abs()
    }

    #[test]
    fn f32_kernel_is_within_two_ulp_of_the_rounded_result() {
        // Against sin and cos of the same argument in f64 rounded to f32 (correctly rounded
        // but for a 2⁻²⁹ chance of a double rounding): at most 2 ulp and rarely more than 1,
        // at every scale up to LIMIT.
        let mut state = 0x05ee_df32_u64;
        let (mut worst, mut two) = (0u32, 0);
        let mut xs = [0.0f32; 24];
        let rounds = 4000;
        for round in 0..rounds {
            let scale = [1.0, 4.0, 100.0, 1023.0][round % 4];
            for x in xs.iter_mut() {
                *x = ((2.0 * uniform(&mut state) - 1.0) * scale) as f32;
            }
            let (s, c) = sin_cos_array(xs);
            for k in 0..xs.len() {
                let (es, ec) = Real::sin_cos(f64::from(xs[k]));
                for off in [ulps32(s[k], es as f32), ulps32(c[k], ec as f32)] {
                    worst = worst.max(off);
                    two += usize::from(off > 1);
                }
            }
        }
        assert!(worst <= 2, "worst {worst} ulp");
        assert!(
            two * 1000 < 2 * rounds * xs.len(),
            "{two} results 2 ulp off"
        );
    }

    #[test]
    fn f32_kernel_keeps_relative_accuracy_near_zeros() {
        // Small arguments (S = 0, C = 1: sin x = sin r, r = x) and the f32s nearest kπ/2 with
        // their neighbours (S or C exactly 0 there), for |k| ≤ 64.
        let mut worst = 0;
        let mut check = |xs: [f32; 7]| {
            let (s, c) = sin_cos_array(xs);
            for d in 0..7 {
                let (es, ec) = Real::sin_cos(f64::from(xs[d]));
                worst = worst
                    .max(ulps32(s[d], es as f32))
                    .max(ulps32(c[d], ec as f32));
            }
        };
        for e in -140..-3 {
            check(core::array::from_fn(|d| {
                libm::ldexpf(1.0 + d as f32 / 7.0, e)
            }));
            check(core::array::from_fn(|d| {
                -libm::ldexpf(1.0 + d as f32 / 9.0, e)
            }));
        }
        for k in -64..=64 {
            let x0 = (k as f64 * core::f64::consts::FRAC_PI_2) as f32;
            check(core::array::from_fn(|d| {
                f32::from_bits((x0.to_bits() as i32 + d as i32 - 3) as u32)
            }));
        }
        assert!(worst <= 2, "worst {worst} ulp");
    }

    #[test]
    fn f32_table_is_correctly_rounded() {
        // Each f32 entry within half an f32 ulp of the double-double sin(kπ/32), cos(kπ/32).
        let pi = Dd(core::f64::consts::PI, 1.224_646_799_147_353_2e-16);
        for k in 0..64 {
            let (es, ec) = sin_cos_dd(pi.mul(Dd(k as f64 / 32.0, 0.0)));
            for (t, e) in TABLE_F32.0[k].into_iter().zip([es, ec]) {
                if k % 16 == 0 {
                    assert!(t == 0.0 || t.abs() == 1.0, "entry {k}: {t:e}, exact");
                    continue;
                }
                let off = ((f64::from(t) - e.0) - e.1).abs();
                let ulp = f64::from(f32::from_bits(t.abs().to_bits() + 1) - t.abs());
                assert!(off <= 0.5 * ulp, "entry {k}: {t:e}");
            }
        }
        for (k, [s, c]) in TABLE_F32.0.iter().enumerate() {
            let [s64, c64] = TABLE.0[k];
            assert_eq!((*s, *c), (s64 as f32, c64 as f32));
        }
    }

    #[test]
    fn f32_reduction_constants() {
        // Every constant an f32; all parts of π/32 but the last of at most 10 significant
        // bits, so n·part is exact for |n| < 2¹⁴, which |x| < LIMIT guarantees.
        let all = [<f32 as Element>::INV_STEP, <f32 as Element>::ROUND];
        for v in all
            .into_iter()
            .chain(<f32 as Element>::STEP.iter().copied())
            .chain(<f32 as Element>::SIN)
            .chain(<f32 as Element>::COS)
        {
            assert_eq!(f64::from(v as f32), v, "{v:e} is not an f32");
        }
        let step = <f32 as Element>::STEP;
        for part in &step[..step.len() - 1] {
            assert_eq!((*part as f32).to_bits() & ((1 << 14) - 1), 0, "{part:e}");
        }
        let sum: f64 = step.iter().sum();
        assert!((sum - core::f64::consts::PI / 32.0).abs() < 1e-16);
        assert_eq!(
            <f32 as Element>::INV_STEP,
            f64::from((32.0 / core::f64::consts::PI) as f32)
        );
        const { assert!(<f32 as Element>::LIMIT * <f32 as Element>::INV_STEP < 16384.0) };
    }

    #[test]
    fn f32_fallback_gives_the_library_values() {
        // Huge, infinite and NaN lanes among ordinary ones, each group of FALLBACK_LANES.
        let mut x = [0.0f32; 9];
        for (k, v) in x.iter_mut().enumerate() {
            *v = 0.3 * k as f32 - 1.1;
        }
        for (k, huge) in [1024.0, -1e5, 3e38, f32::INFINITY, f32::NAN]
            .into_iter()
            .cycle()
            .take(9)
            .enumerate()
        {
            let mut xk = x;
            xk[k] = huge;
            let (s, c) = sin_cos_array(xk);
            let (es, ec) = Real::sin_cos(huge);
            if huge.is_finite() {
                assert_eq!(
                    (s[k].to_bits(), c[k].to_bits()),
                    (es.to_bits(), ec.to_bits())
                );
            } else {
                assert!(s[k].is_nan() && c[k].is_nan(), "lane {k}: NaN for {huge}");
            }
            for l in (0..9).filter(|&l| l != k) {
                let (s1, c1) = sin_cos_array([xk[l]]);
                assert_eq!((s[l], c[l]), (s1[0], c1[0]), "lane {l}");
            }
        }
    }
}
