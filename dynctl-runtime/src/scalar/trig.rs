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

/// Sines and cosines of every element of `x`.
///
/// Each stage runs over all lanes before the next, so that the chains of the lanes are
/// interleaved and their latencies overlap. The multiply-adds are [`Real::mul_add`]: FMA
/// instructions where the target has them (faster: docs/benchmarks.md, "The sine/cosine
/// kernel"), bit-identical to the unfused expressions elsewhere.
#[inline(always)]
pub(crate) fn sin_cos_array_f64<const K: usize>(x: [f64; K]) -> ([f64; K], [f64; K]) {
    let mut s = [0.0; K];
    let mut c = [0.0; K];
    let mut r = [0.0; K];
    each_lane::<K>(|l| {
        let t = rounded(x[l]);
        [s[l], c[l]] = table(t);
        r[l] = remainder(x[l], t);
    });
    let mut sin = [0.0; K];
    let mut cos = [0.0; K];
    each_lane::<K>(|l| (sin[l], cos[l]) = combine(r[l], s[l], c[l]));
    // Rare: a huge or non-finite angle gets the scalar library function, checked per group of
    // `FALLBACK_LANES` lanes (see there). `|` rather than `any`: vector compares instead of a
    // branch per element.
    let mut first = 0;
    while first < K {
        let lanes = first..K.min(first + FALLBACK_LANES);
        let mut outside = false;
        for l in lanes.clone() {
            outside |= !in_range(x[l]);
        }
        if outside {
            for l in lanes {
                if !in_range(x[l]) {
                    (sin[l], cos[l]) = Real::sin_cos(x[l]);
                }
            }
        }
        first += FALLBACK_LANES;
    }
    (sin, cos)
}

/// [`sin_cos_array_f64`] on the `L` lanes of each of the vectors `x` (a lane scalar over
/// `f64`), lane for lane the same operations, so the same bits: each stage over all `K`
/// vectors before the next (their chains interleaved), the table looked up lane by lane, and
/// one range check over every lane of every vector.
#[inline(always)]
pub(crate) fn sin_cos_lanes_f64<V, const L: usize, const K: usize>(x: [V; K]) -> ([V; K], [V; K])
where
    V: Real + Into<[f64; L]> + From<[f64; L]>,
{
    let mut sin = [V::zero(); K];
    let mut cos = [V::zero(); K];
    let mut t = [V::zero(); K];
    for k in 0..K {
        t[k] = rounded(x[k]);
    }
    let mut r = [V::zero(); K];
    for k in 0..K {
        r[k] = remainder(x[k], t[k]);
    }
    for k in 0..K {
        let (mut s, mut c) = ([0.0; L], [0.0; L]);
        let tk: [f64; L] = t[k].into();
        for l in 0..L {
            [s[l], c[l]] = table(tk[l]);
        }
        (sin[k], cos[k]) = combine(r[k], V::from(s), V::from(c));
    }
    let mut outside = false;
    for xk in x {
        let xk: [f64; L] = xk.into();
        for v in xk {
            outside |= !in_range(v);
        }
    }
    if outside {
        for k in 0..K {
            let xk: [f64; L] = x[k].into();
            let (mut s, mut c): ([f64; L], [f64; L]) = (sin[k].into(), cos[k].into());
            for l in 0..L {
                if !in_range(xk[l]) {
                    (s[l], c[l]) = Real::sin_cos(xk[l]);
                }
            }
            (sin[k], cos[k]) = (V::from(s), V::from(c));
        }
    }
    (sin, cos)
}

/// `t = x · 32/π + ROUND`: `t − ROUND` is n = round(x · 32/π), and the low bits of `t` are n.
#[inline(always)]
fn rounded<E: Real>(x: E) -> E {
    x.mul_add(E::from_f64(INV_STEP), E::from_f64(ROUND))
}

/// `[sin(nπ/32), cos(nπ/32)]` for n mod 64 from the low bits of `t` ([`rounded`]).
#[inline(always)]
fn table(t: f64) -> [f64; 2] {
    TABLE.0[(t.to_bits() & 63) as usize]
}

/// r = x − n·π/32 (|r| ≤ π/64) in three Cody–Waite parts, n from `t` ([`rounded`]).
#[inline(always)]
fn remainder<E: Real>(x: E, t: E) -> E {
    let n = t - E::from_f64(ROUND);
    let step = |part: f64, acc: E| (-n).mul_add(E::from_f64(part), acc);
    step(STEP_3, step(STEP_2, step(STEP_1, x)))
}

/// sin x and cos x from r ([`remainder`]) and the table's `s`, `c` ([`table`]).
#[inline(always)]
fn combine<E: Real>(r: E, s: E, c: E) -> (E, E) {
    let k = E::from_f64;
    let z = r * r;
    // z² splits each polynomial in two halves evaluated side by side: a shorter chain.
    let z2 = z * z;
    let sin_r = (r * z).mul_add(z2.mul_add(k(S3), z.mul_add(k(S2), k(S1))), r);
    let cos_r_m1 = z * z2.mul_add(z.mul_add(k(C3), k(C2)), z.mul_add(k(C1), k(-0.5)));
    // sin(a + r) = sin a + (sin a (cos r − 1) + cos a sin r), cos likewise.
    (
        s + s.mul_add(cos_r_m1, c * sin_r),
        c + c.mul_add(cos_r_m1, -(s * sin_r)),
    )
}

/// Whether the kernel covers `x`: |x| < 2¹⁹, not NaN.
#[inline(always)]
fn in_range(x: f64) -> bool {
    x.abs() < LIMIT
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
            let (s, c) = sin_cos_array_f64(xs);
            for k in 0..64 {
                let (es, ec) = Real::sin_cos(xs[k]);
                worst = worst.max((s[k] - es).abs()).max((c[k] - ec).abs());
            }
        }
        assert!(worst < 4e-16, "worst absolute error {worst:e}");
        // Exact quadrant boundaries and the fallback path.
        let (s, c) = sin_cos_array_f64([0.0, core::f64::consts::FRAC_PI_2, 1e7, f64::NAN]);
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
            let (s, c) = sin_cos_array_f64(xs);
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
            let (s, c) = sin_cos_array_f64(xs);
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
            let (s, c) = sin_cos_array_f64(xk);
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
            let (s, c) = sin_cos_array_f64(x);
            for k in 0..K {
                let (s1, c1) = sin_cos_array_f64([x[k]]);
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
        let _ = sin_cos_array_f64([0.0; 0]);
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
}
