//! The scalar every algorithm is written over.
//!
//! [`Real`] is deliberately small: the field operations, the sine and cosine of a joint
//! coordinate, fused multiply-adds and conversion from `f64`. It is implemented for `f64` and `f32`, and by the symbolic scalar of
//! `dynctl-codegen`, whose operations record an expression graph instead of computing. Because
//! the algorithms never branch on a scalar's value, running them on the symbolic scalar traces
//! exactly the arithmetic they perform on numbers.

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// A real number type the dynamics algorithms can run on.
///
/// Implementations must behave like a field with `sin` and `cos`; the algorithms never
/// compare values, so a symbolic implementation sees every operation they perform. The only
/// transcendental they take is `sin_cos` of a joint coordinate.
pub trait Real:
    Copy
    + Debug
    + PartialEq
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
{
    /// The additive identity.
    fn zero() -> Self;
    /// The multiplicative identity.
    fn one() -> Self;
    /// Converts a model constant.
    fn from_f64(x: f64) -> Self;
    /// `(sin x, cos x)`.
    fn sin_cos(self) -> (Self, Self);
    /// `self · a + b`. Generated code writes every sum of a product and another term with
    /// it, and the runtime's vector primitives (dot, cross and matrix–vector products) use it:
    /// `f64` and `f32` fuse it into one FMA instruction (one rounding) when the target has FMA
    /// and `std` is on (x86-64 built with `-C target-cpu=x86-64-v3` or newer, every aarch64),
    /// and compute `self * a + b` otherwise. A symbolic implementation records the sum
    /// `b + self · a`.
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        self * a + b
    }
    /// `self · a − b`, fused like [`mul_add`](Self::mul_add). A symbolic implementation
    /// records the difference `self · a − b`.
    #[inline(always)]
    fn mul_sub(self, a: Self, b: Self) -> Self {
        self.mul_add(a, -b)
    }
    /// The sines and cosines of every element, `(sin x, cos x)` as two arrays. Generated code
    /// evaluates all joint angles with one call; `f64` uses a branch-free kernel that
    /// vectorises, other types call [`sin_cos`](Self::sin_cos) per element.
    #[inline(always)]
    fn sin_cos_array<const K: usize>(x: [Self; K]) -> ([Self; K], [Self; K]) {
        let mut s = [Self::zero(); K];
        let mut c = [Self::zero(); K];
        for k in 0..K {
            (s[k], c[k]) = x[k].sin_cos();
        }
        (s, c)
    }
}

impl Real for f64 {
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        #[cfg(all(feature = "std", any(target_feature = "fma", target_arch = "aarch64")))]
        #[allow(clippy::disallowed_methods)] // the one place: the target has FMA
        {
            f64::mul_add(self, a, b)
        }
        #[cfg(not(all(feature = "std", any(target_feature = "fma", target_arch = "aarch64"))))]
        {
            self * a + b
        }
    }
    #[inline(always)]
    fn sin_cos_array<const K: usize>(x: [Self; K]) -> ([Self; K], [Self; K]) {
        crate::scalar::trig::sin_cos_array_f64(x)
    }
    #[inline(always)]
    fn zero() -> Self {
        0.0
    }
    #[inline(always)]
    fn one() -> Self {
        1.0
    }
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        {
            #[cfg(feature = "std")]
            {
                f64::sin_cos(self)
            }
            #[cfg(not(feature = "std"))]
            {
                libm::sincos(self)
            }
        }
    }
}

impl Real for f32 {
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        #[cfg(all(feature = "std", any(target_feature = "fma", target_arch = "aarch64")))]
        #[allow(clippy::disallowed_methods)] // the one place: the target has FMA
        {
            f32::mul_add(self, a, b)
        }
        #[cfg(not(all(feature = "std", any(target_feature = "fma", target_arch = "aarch64"))))]
        {
            self * a + b
        }
    }
    #[inline(always)]
    fn zero() -> Self {
        0.0
    }
    #[inline(always)]
    fn one() -> Self {
        1.0
    }
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        x as f32
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        {
            #[cfg(feature = "std")]
            {
                f32::sin_cos(self)
            }
            #[cfg(not(feature = "std"))]
            {
                libm::sincosf(self)
            }
        }
    }
}

/// A numeric scalar for the [`RobotModel`](crate::RobotModel) API: a [`Real`] that nalgebra
/// also knows as a `RealField` (`f64`, `f32`).
pub trait Float: Real + nalgebra::RealField {}
impl<T: Real + nalgebra::RealField> Float for T {}

#[cfg(test)]
mod tests {
    use super::Real;

    /// Whether `mul_add` compiles to one FMA instruction in this build.
    const FUSED: bool = cfg!(all(
        feature = "std",
        any(target_feature = "fma", target_arch = "aarch64")
    ));

    #[test]
    fn mul_add_rounds_once_exactly_when_fused() {
        // (1 + ε)(1 − ε) − 1 = −ε² exactly; unfused, the product rounds to 1 first.
        let e = 1.0 / (1u64 << 30) as f64;
        let r = Real::mul_add(1.0 + e, 1.0 - e, -1.0);
        assert_eq!(r, if FUSED { -e * e } else { 0.0 });
        assert_eq!(Real::mul_sub(1.0 + e, 1.0 - e, 1.0), r);
        let e = 1.0 / (1u32 << 13) as f32;
        let r = Real::mul_add(1.0 + e, 1.0 - e, -1.0f32);
        assert_eq!(r, if FUSED { -e * e } else { 0.0 });
        // Ordinary values either way.
        assert_eq!(Real::mul_add(3.0, 4.0, 5.0f64), 17.0);
        assert_eq!(Real::mul_sub(3.0, 4.0, 5.0f64), 7.0);
    }
}
