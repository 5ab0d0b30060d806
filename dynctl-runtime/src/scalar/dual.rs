//! Forward-mode dual numbers: a [`Real`] that carries a directional derivative.
//!
//! `Dual { re, eps }` stands for `re + eps·ε` with `ε² = 0`. Running a generic algorithm on
//! duals whose `eps` parts seed a direction `d` of its inputs returns, in the `eps` parts of
//! its outputs, the derivative of the outputs along `d` — exact, not a finite difference. The
//! derivatives of [`algorithms::derivatives`](crate::algorithms::derivatives) are built this
//! way from the same RNEA, ABA and CRBA every other function uses; over the symbolic scalar of
//! `dynctl-codegen` the `re` parts are the primal nodes (hash-consed, so shared by every
//! direction) and the `eps` parts of zero seeds fold away.

use crate::Real;
use core::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// A dual number `re + eps·ε` (`ε² = 0`) over a [`Real`] `T`.
///
/// ```
/// use dynctl_runtime::{Dual, Real};
/// // d/dx (x sin x) at x = 0.5
/// let x = Dual::variable(0.5_f64);
/// let (s, _) = x.sin_cos();
/// let y = x * s;
/// assert!((y.eps - (0.5_f64.sin() + 0.5 * 0.5_f64.cos())).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual<T> {
    /// The value.
    pub re: T,
    /// The derivative along the seeded direction.
    pub eps: T,
}

impl<T: Real> Dual<T> {
    /// `x` with zero derivative (a quantity that does not depend on the direction).
    #[inline(always)]
    pub fn constant(x: T) -> Self {
        Dual {
            re: x,
            eps: T::zero(),
        }
    }

    /// `x` with unit derivative (the variable being differentiated by).
    #[inline(always)]
    pub fn variable(x: T) -> Self {
        Dual {
            re: x,
            eps: T::one(),
        }
    }
}

impl<T: Real> Add for Dual<T> {
    type Output = Self;
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        Dual {
            re: self.re + b.re,
            eps: self.eps + b.eps,
        }
    }
}

impl<T: Real> Sub for Dual<T> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, b: Self) -> Self {
        Dual {
            re: self.re - b.re,
            eps: self.eps - b.eps,
        }
    }
}

impl<T: Real> Mul for Dual<T> {
    type Output = Self;
    // (a + a'ε)(b + b'ε) = ab + (a b' + a' b)ε
    #[inline(always)]
    fn mul(self, b: Self) -> Self {
        Dual {
            re: self.re * b.re,
            eps: self.re.mul_add(b.eps, self.eps * b.re),
        }
    }
}

impl<T: Real> Div for Dual<T> {
    type Output = Self;
    // (a/b)' = (a' − (a/b) b') / b
    #[inline(always)]
    fn div(self, b: Self) -> Self {
        let re = self.re / b.re;
        Dual {
            re,
            eps: (self.eps - re * b.eps) / b.re,
        }
    }
}

impl<T: Real> Neg for Dual<T> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Dual {
            re: -self.re,
            eps: -self.eps,
        }
    }
}

impl<T: Real> AddAssign for Dual<T> {
    #[inline(always)]
    fn add_assign(&mut self, b: Self) {
        *self = *self + b;
    }
}

impl<T: Real> SubAssign for Dual<T> {
    #[inline(always)]
    fn sub_assign(&mut self, b: Self) {
        *self = *self - b;
    }
}

impl<T: Real> MulAssign for Dual<T> {
    #[inline(always)]
    fn mul_assign(&mut self, b: Self) {
        *self = *self * b;
    }
}

// nalgebra's matrix products ask their scalar for these (the constrained dynamics'
// derivatives run its kinematics on duals).
impl<T: Real> num_traits::Zero for Dual<T> {
    #[inline(always)]
    fn zero() -> Self {
        Dual::constant(T::zero())
    }
    #[inline(always)]
    fn is_zero(&self) -> bool {
        self.re == T::zero() && self.eps == T::zero()
    }
}

impl<T: Real> num_traits::One for Dual<T> {
    #[inline(always)]
    fn one() -> Self {
        Dual::constant(T::one())
    }
}

impl<T: Real> Real for Dual<T> {
    #[inline(always)]
    fn zero() -> Self {
        Dual::constant(T::zero())
    }
    #[inline(always)]
    fn one() -> Self {
        Dual::constant(T::one())
    }
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        Dual::constant(T::from_f64(x))
    }
    // sin(a + a'ε) = sin a + a' cos a ε ;  cos(a + a'ε) = cos a − a' sin a ε
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        (
            Dual {
                re: s,
                eps: self.eps * c,
            },
            Dual {
                re: c,
                eps: -(self.eps * s),
            },
        )
    }
    // a b + c, derivative a b' + a' b + c'
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        Dual {
            re: self.re.mul_add(a.re, b.re),
            eps: self.re.mul_add(a.eps, self.eps.mul_add(a.re, b.eps)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Dual;
    use crate::Real;

    #[test]
    fn quotient_and_chain_rules() {
        // f(x) = cos(x) / (1 + x²), f'(x) = (−sin x (1 + x²) − 2x cos x) / (1 + x²)²
        let x0 = 0.7_f64;
        let x = Dual::variable(x0);
        let (_, c) = x.sin_cos();
        let f = c / (Dual::one() + x * x);
        let d = 1.0 + x0 * x0;
        let expected = (-x0.sin() * d - 2.0 * x0 * x0.cos()) / (d * d);
        assert!((f.re - x0.cos() / d).abs() < 1e-15);
        assert!((f.eps - expected).abs() < 1e-15);
        // mul_add matches the unfused product and sum.
        let y = Dual {
            re: 1.5,
            eps: -0.25,
        };
        let fused = x.mul_add(y, f);
        let plain = x * y + f;
        assert!((fused.re - plain.re).abs() < 1e-15);
        assert!((fused.eps - plain.eps).abs() < 1e-15);
    }
}
