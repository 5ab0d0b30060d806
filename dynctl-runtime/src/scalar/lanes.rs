//! Lane scalars ([`Lanes`]): `F64x4`, `F64x8`, `F32x8`.

use core::fmt;
use core::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

use crate::scalar::trig;
use crate::Real;

/// A [`Real`] made of `LANES` values of the scalar `S`, each operation acting on every lane.
///
/// Lane scalars: several `f64` or `f32` values that every [`Real`] operation acts on at once,
/// one SIMD register wide, so that the same (generated or generic) code evaluates one state per
/// lane: a `SVector<F64x4, N>` holds four configurations, lane `k` of every entry being state
/// `k` (structure of arrays).
///
/// | type | lanes | register | where it is native |
/// |---|---|---|---|
/// | [`F64x4`] | 4 × `f64` | 256 bits | AVX (x86-64-v3), two SSE2 or NEON halves elsewhere |
/// | [`F64x8`] | 8 × `f64` | 512 bits | AVX-512 (x86-64-v4), two [`F64x4`] elsewhere |
/// | [`F32x8`] | 8 × `f32` | 256 bits | AVX, two halves elsewhere |
///
/// The arithmetic is the `wide` crate's (stable Rust, `no_std`, an explicit instruction per
/// operation where the target has it and a portable fallback where it has not). The `f64`
/// lane types compute each lane exactly as `f64` computes it: the four field operations are
/// IEEE operations, [`Real::mul_add`] is one FMA exactly where `f64`'s is (the target has FMA),
/// [`Real::sin_cos_array`] runs `f64`'s own vectorised kernel on the lanes and
/// [`Real::sin_cos`] the library `sin_cos` per lane, so lane `k` of a lane call is bit for bit
/// the `f64` call on state `k`. [`F32x8`] takes `wide`'s vectorised `sin_cos` (a few ulp of
/// `f32`), so it agrees with the `f32` call to `f32` precision, not bit for bit.
///
/// ```
/// use dynctl_runtime::nalgebra::SVector;
/// use dynctl_runtime::{F64x4, GenericModel, Lanes, RobotModel};
///
/// let arm = GenericModel::<2>::new(dynctl_runtime::model::examples::planar_2r(), None)?;
/// // Four configurations, one per lane.
/// let q = SVector::<F64x4, 2>::from_fn(|j, _| F64x4::from_fn(|k| 0.3 * k as f64 - 0.2 * j as f64));
/// let g = arm.gravity(&q);
/// for k in 0..F64x4::LANES {
///     let one = arm.gravity(&q.map(|x| x.lane(k)));
///     assert_eq!(g.map(|x| x.lane(k)), one);
/// }
/// # Ok::<(), dynctl_runtime::Error>(())
/// ```
pub trait Lanes<S: Real>: Real {
    /// The number of lanes.
    const LANES: usize;
    /// Every lane `x`.
    fn splat(x: S) -> Self;
    /// Lane `k` is `f(k)`.
    fn from_fn(f: impl FnMut(usize) -> S) -> Self;
    /// Lane `k` (`k < LANES`; a larger `k` panics).
    fn lane(self, k: usize) -> S;
    /// Unpacks lanes: lane `k` of `src[i]` into entry `i` of `dst(&mut out[k])`, for every
    /// `i` and every `k < out.len()` (at most `LANES`; each `dst` at least as long as `src`).
    /// With every lane asked for, `src` goes in blocks of `LANES` entries, each transposed in
    /// registers and stored a whole vector at a time into each destination.
    fn scatter<T>(src: &[Self], out: &mut [T], dst: impl Fn(&mut T) -> &mut [S]);
}

/// [`Lanes::scatter`] of `src` (entries `first..` of the whole) one entry at a time.
#[inline(always)]
fn scatter_each<S: Real, L: Lanes<S>, T>(
    src: &[L],
    first: usize,
    out: &mut [T],
    dst: &impl Fn(&mut T) -> &mut [S],
) {
    for (i, &x) in src.iter().enumerate() {
        for (k, o) in out.iter_mut().enumerate() {
            dst(o)[first + i] = x.lane(k);
        }
    }
}

/// Declares a lane type over a `wide` vector: its operators, [`Real`] and [`Lanes`].
/// `$kernel` is [`Real::sin_cos_array`] (the sines and cosines of an array of `K` vectors, `K`
/// being that method's), `$sin_cos` is [`Real::sin_cos`], `$transpose` the `LANES`×`LANES`
/// transpose of [`Lanes::scatter`].
macro_rules! lane_type {
    ($(#[$doc:meta])* $name:ident($wide:ty, $scalar:ty, $lanes:literal),
     kernel = $kernel:expr, sin_cos = $sin_cos:expr, transpose = $transpose:expr) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Default, PartialEq)]
        #[repr(transparent)]
        pub struct $name($wide);

        impl $name {
            /// The lanes as an array.
            #[inline(always)]
            pub fn to_array(self) -> [$scalar; $lanes] {
                self.0.to_array()
            }
            /// The lanes of an array.
            #[inline(always)]
            pub fn new(lanes: [$scalar; $lanes]) -> Self {
                $name(<$wide>::new(lanes))
            }
        }

        impl fmt::Debug for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "{}{:?}", stringify!($name), self.to_array())
            }
        }

        impl From<[$scalar; $lanes]> for $name {
            #[inline(always)]
            fn from(lanes: [$scalar; $lanes]) -> Self {
                $name::new(lanes)
            }
        }

        lane_type!(@binary $name, Add, add, AddAssign, add_assign, +);
        lane_type!(@binary $name, Sub, sub, SubAssign, sub_assign, -);
        lane_type!(@binary $name, Mul, mul, MulAssign, mul_assign, *);

        impl Div for $name {
            type Output = Self;
            #[inline(always)]
            fn div(self, rhs: Self) -> Self {
                $name(self.0 / rhs.0)
            }
        }

        impl Neg for $name {
            type Output = Self;
            #[inline(always)]
            fn neg(self) -> Self {
                $name(-self.0)
            }
        }

        impl Real for $name {
            #[inline(always)]
            fn zero() -> Self {
                $name(<$wide>::splat(0.0))
            }
            #[inline(always)]
            fn one() -> Self {
                $name(<$wide>::splat(1.0))
            }
            #[inline(always)]
            fn from_f64(x: f64) -> Self {
                $name(<$wide>::splat(<$scalar as Real>::from_f64(x)))
            }
            #[inline(always)]
            fn sin_cos(self) -> (Self, Self) {
                $sin_cos(self)
            }
            #[inline(always)]
            fn mul_add(self, a: Self, b: Self) -> Self {
                // `wide` fuses exactly where the target has FMA, as `f64`'s `mul_add` does.
                $name(self.0.mul_add(a.0, b.0))
            }
            #[inline(always)]
            fn sin_cos_array<const K: usize>(x: [Self; K]) -> ([Self; K], [Self; K]) {
                $kernel(x)
            }
        }

        impl Lanes<$scalar> for $name {
            const LANES: usize = $lanes;
            #[inline(always)]
            fn splat(x: $scalar) -> Self {
                $name(<$wide>::splat(x))
            }
            #[inline(always)]
            fn from_fn(f: impl FnMut(usize) -> $scalar) -> Self {
                $name::new(core::array::from_fn(f))
            }
            #[inline(always)]
            fn lane(self, k: usize) -> $scalar {
                self.to_array()[k]
            }
            #[inline(always)]
            fn scatter<T>(src: &[Self], out: &mut [T], dst: impl Fn(&mut T) -> &mut [$scalar]) {
                if out.len() != $lanes {
                    return scatter_each(src, 0, out, &dst);
                }
                let blocks = src.chunks_exact($lanes);
                let done = src.len() - blocks.remainder().len();
                for (b, block) in blocks.enumerate() {
                    let rows = $transpose(core::array::from_fn(|j| block[j].0));
                    for (o, row) in out.iter_mut().zip(rows) {
                        dst(o)[b * $lanes..][..$lanes].copy_from_slice(&row.to_array());
                    }
                }
                scatter_each(&src[done..], done, out, &dst);
            }
        }
    };
    (@binary $name:ident, $op:ident, $f:ident, $assign:ident, $fa:ident, $sym:tt) => {
        impl $op for $name {
            type Output = Self;
            #[inline(always)]
            fn $f(self, rhs: Self) -> Self {
                $name(self.0 $sym rhs.0)
            }
        }
        impl $assign for $name {
            #[inline(always)]
            fn $fa(&mut self, rhs: Self) {
                *self = *self $sym rhs;
            }
        }
    };
}

/// The library `sin_cos` of `f64` on each lane (what `f64`'s [`Real::sin_cos`] computes), so
/// each lane's bits are the scalar call's.
#[inline(always)]
fn per_lane_f64<const L: usize, V: Into<[f64; L]> + From<[f64; L]>>(x: V) -> (V, V) {
    let x: [f64; L] = x.into();
    let (mut s, mut c) = ([0.0; L], [0.0; L]);
    for k in 0..L {
        (s[k], c[k]) = <f64 as Real>::sin_cos(x[k]);
    }
    (V::from(s), V::from(c))
}

impl From<F64x4> for [f64; 4] {
    #[inline(always)]
    fn from(x: F64x4) -> Self {
        x.to_array()
    }
}

impl From<F64x8> for [f64; 8] {
    #[inline(always)]
    fn from(x: F64x8) -> Self {
        x.to_array()
    }
}

/// The transpose of four `f64x4` (lane `j` of `v[i]` is lane `i` of result `j`) in 256-bit
/// shuffles: two unpacks and a 128-bit permute per pair of rows, so that the scatter stores
/// each row whole. (`wide`'s own goes through 128-bit halves, and its rows were then stored
/// half by half: twice the stores.)
#[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
#[inline(always)]
fn transpose_f64x4(v: [wide::f64x4; 4]) -> [wide::f64x4; 4] {
    use safe_arch::{m256d, permute2z_m256d, unpack_hi_m256d, unpack_lo_m256d};
    let [a, b, c, d] = v.map(|x| m256d::from_array(x.to_array()));
    let (ab_lo, ab_hi) = (unpack_lo_m256d(a, b), unpack_hi_m256d(a, b));
    let (cd_lo, cd_hi) = (unpack_lo_m256d(c, d), unpack_hi_m256d(c, d));
    [
        permute2z_m256d::<0x20>(ab_lo, cd_lo),
        permute2z_m256d::<0x20>(ab_hi, cd_hi),
        permute2z_m256d::<0x31>(ab_lo, cd_lo),
        permute2z_m256d::<0x31>(ab_hi, cd_hi),
    ]
    .map(|x| wide::f64x4::new(x.to_array()))
}

/// `wide`'s transpose of four `f64x4` where the target has no AVX.
#[cfg(not(all(target_arch = "x86_64", target_feature = "avx")))]
#[inline(always)]
fn transpose_f64x4(v: [wide::f64x4; 4]) -> [wide::f64x4; 4] {
    wide::f64x4::transpose(v)
}

lane_type! {
    /// Four `f64` lanes (one AVX register): lane `k` of every result is, bit for bit, the `f64`
    /// result of state `k` (see [`Lanes`]).
    F64x4(wide::f64x4, f64, 4),
    kernel = trig::sin_cos_lanes_f64::<F64x4, 4, K>,
    sin_cos = per_lane_f64::<4, F64x4>,
    transpose = transpose_f64x4
}

lane_type! {
    /// Eight `f64` lanes (one AVX-512 register; two AVX registers on other targets): lane `k`
    /// of every result is, bit for bit, the `f64` result of state `k`.
    F64x8(wide::f64x8, f64, 8),
    kernel = trig::sin_cos_lanes_f64::<F64x8, 8, K>,
    sin_cos = per_lane_f64::<8, F64x8>,
    transpose = wide::f64x8::transpose
}

lane_type! {
    /// Eight `f32` lanes (one AVX register), with `wide`'s vectorised `sin_cos`: agrees with the
    /// `f32` call on each state to `f32` precision.
    F32x8(wide::f32x8, f32, 8),
    kernel = sin_cos_each_f32x8::<K>,
    sin_cos = sin_cos_f32x8,
    transpose = wide::f32x8::transpose
}

/// [`sin_cos_f32x8`] of each vector.
#[inline(always)]
fn sin_cos_each_f32x8<const K: usize>(x: [F32x8; K]) -> ([F32x8; K], [F32x8; K]) {
    let mut s = [F32x8::zero(); K];
    let mut c = [F32x8::zero(); K];
    for k in 0..K {
        (s[k], c[k]) = sin_cos_f32x8(x[k]);
    }
    (s, c)
}

/// `wide`'s vectorised sine and cosine of every lane, for both of [`F32x8`]'s entry points.
#[inline(always)]
fn sin_cos_f32x8(x: F32x8) -> (F32x8, F32x8) {
    let (s, c) = x.0.sin_cos();
    (F32x8(s), F32x8(c))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every operation acts lane by lane, exactly as on the scalar.
    #[test]
    fn operations_are_lanewise_and_exact() {
        let a = [0.3, -1.7, 2.5e3, 1e-300];
        let b = [-4.1, 0.25, 7.0, 3.0];
        let c = [1.0, 2.0, -3.0, 0.5];
        let (x, y, z) = (F64x4::new(a), F64x4::new(b), F64x4::new(c));
        for k in 0..4 {
            assert_eq!((x + y).lane(k), a[k] + b[k]);
            assert_eq!((x - y).lane(k), a[k] - b[k]);
            assert_eq!((x * y).lane(k), a[k] * b[k]);
            assert_eq!((x / y).lane(k), a[k] / b[k]);
            assert_eq!((-x).lane(k), -a[k]);
            assert_eq!(x.mul_add(y, z).lane(k), Real::mul_add(a[k], b[k], c[k]));
            assert_eq!(x.sin_cos().0.lane(k), Real::sin_cos(a[k]).0);
            let (s, cs) = F64x4::sin_cos_array([x, y]);
            let (s1, c1) = f64::sin_cos_array([a[k], b[k]]);
            assert_eq!([s[0].lane(k), s[1].lane(k)], s1);
            assert_eq!([cs[0].lane(k), cs[1].lane(k)], c1);
        }
        let w = F64x8::from_fn(|k| k as f64 - 3.5);
        let (s, _) = F64x8::sin_cos_array([w]);
        for k in 0..8 {
            assert_eq!(s[0].lane(k), f64::sin_cos_array([k as f64 - 3.5]).0[0]);
        }
        assert_eq!(F64x4::from_f64(2.0), F64x4::splat(2.0));
        let mut m = x;
        m *= y;
        assert_eq!(m, x * y);
        m += z;
        assert_eq!(m, x * y + z);
        m -= x;
        assert_eq!(m, x * y + z - x);
    }

    /// The lane kernel gives every lane the `f64` kernel's bits, for arrays of several vectors,
    /// with out-of-range lanes (huge, infinite, NaN) among in-range ones in the same vector, in
    /// one vector of several, or in none.
    #[test]
    fn lane_sine_cosine_is_the_f64_kernel_lane_for_lane() {
        fn check<L: Lanes<f64>, const K: usize>(x: [L; K]) {
            let (s, c) = L::sin_cos_array(x);
            for (k, xk) in x.iter().enumerate() {
                for l in 0..L::LANES {
                    let (s1, c1) = f64::sin_cos_array([xk.lane(l)]);
                    assert_eq!(
                        s[k].lane(l).to_bits(),
                        s1[0].to_bits(),
                        "sin of {k}, lane {l}"
                    );
                    assert_eq!(
                        c[k].lane(l).to_bits(),
                        c1[0].to_bits(),
                        "cos of {k}, lane {l}"
                    );
                }
            }
        }
        let odd = [1e7, f64::INFINITY, f64::NAN, -3e6];
        let x = |i: usize| (i as f64 * 0.731 - 5.0) * 1.9;
        let plain4: [F64x4; 5] = core::array::from_fn(|k| F64x4::from_fn(|l| x(4 * k + l)));
        check(plain4);
        let mut some4 = plain4;
        some4[3] = F64x4::from_fn(|l| if l == 2 { odd[l] } else { x(l) });
        check(some4);
        check([F64x4::new(odd)]);
        // multiples of −π/2, the first −0
        check([F64x4::from_fn(|l| -core::f64::consts::FRAC_PI_2 * l as f64)]);
        let mut some8: [F64x8; 3] = core::array::from_fn(|k| F64x8::from_fn(|l| x(8 * k + l)));
        some8[0] = F64x8::from_fn(|l| if l % 3 == 1 { odd[l % 4] } else { x(l) });
        check(some8);
        check::<F64x4, 0>([]);
    }

    /// `scatter` writes lane `k` of entry `i` to entry `i` of output `k`: whole blocks
    /// (transposed), the entries after the last block, and fewer outputs than lanes.
    #[test]
    fn scatter_unpacks_every_lane_in_place() {
        fn check<S: Real, L: Lanes<S>>(src: &[L], outputs: usize) {
            let mut out = vec![[S::zero(); 11]; outputs];
            L::scatter(src, &mut out, |o| &mut o[..]);
            for (k, o) in out.iter().enumerate() {
                for (i, x) in src.iter().enumerate() {
                    assert!(o[i] == x.lane(k), "entry {i} of lane {k}");
                }
                assert!(o[src.len()..].iter().all(|&v| v == S::zero()));
            }
        }
        let wide64: Vec<F64x4> = (0..10)
            .map(|i| F64x4::from_fn(|k| (10 * i + k + 1) as f64))
            .collect();
        let wide32: Vec<F32x8> = (0..11)
            .map(|i| F32x8::from_fn(|k| (10 * i + k + 1) as f32))
            .collect();
        let wide64x8: Vec<F64x8> = (0..9)
            .map(|i| F64x8::from_fn(|k| (10 * i + k + 1) as f64))
            .collect();
        for n in [0, 3, 4, 10] {
            check(&wide64[..n], 4);
            check(&wide64[..n], 3);
        }
        for n in [7, 8, 11] {
            check(&wide32[..n], 8);
            check(&wide32[..n], 5);
        }
        check(&wide64x8, 8);
        check(&wide64x8, 1);
    }

    #[test]
    fn f32_lanes_agree_with_f32_to_its_precision() {
        let x = F32x8::from_fn(|k| 0.9 * k as f32 - 3.0);
        let (s, c) = F32x8::sin_cos_array([x]);
        for k in 0..8 {
            let (es, ec) = (0.9 * k as f64 - 3.0).sin_cos();
            assert!((f64::from(s[0].lane(k)) - es).abs() < 4e-7, "sin lane {k}");
            assert!((f64::from(c[0].lane(k)) - ec).abs() < 4e-7, "cos lane {k}");
        }
        assert_eq!(
            format!("{:?}", F64x4::splat(1.0)),
            "F64x4[1.0, 1.0, 1.0, 1.0]"
        );
    }
}
