//! Where the algorithms keep their per-body temporaries.
//!
//! The algorithms are written once over a [`Storage`] policy: [`Fixed<N>`] keeps every
//! per-body quantity in a `[E; N]` array on the stack (no allocation, for robots whose size is
//! known at compile time), [`Dynamic`] in a `Vec` (for models loaded at run time, and for the
//! symbolic tracing of `dynctl-codegen`).

use alloc::vec::Vec;
use core::ops::IndexMut;

/// A family of per-body arrays.
pub trait Storage {
    /// An array of `n` values of `E`.
    type Array<E: Copy>: IndexMut<usize, Output = E> + AsRef<[E]> + AsMut<[E]>;
    /// An array of `n` copies of `value`.
    ///
    /// # Panics
    /// [`Fixed<N>`] panics when `n != N`; the model types check this once at construction.
    fn filled<E: Copy>(n: usize, value: E) -> Self::Array<E>;
    /// An `n × n` matrix of `E`, column-major as one slice (per-call matrix workspaces such
    /// as the factor of `M` in `M⁻¹`).
    type Square<E: Copy>: AsRef<[E]> + AsMut<[E]>;
    /// An `n × n` matrix filled with `value`.
    ///
    /// # Panics
    /// [`Fixed<N>`] panics when `n != N`, like [`filled`](Self::filled).
    fn square<E: Copy>(n: usize, value: E) -> Self::Square<E>;
}

/// `N × N` values on the stack, seen as one column-major slice of `N²` (the
/// [`Storage::Square`] of [`Fixed<N>`]).
#[derive(Clone, Copy, Debug)]
pub struct SquareArray<E, const N: usize>(pub [[E; N]; N]);

impl<E, const N: usize> AsRef<[E]> for SquareArray<E, N> {
    #[inline(always)]
    fn as_ref(&self) -> &[E] {
        self.0.as_flattened()
    }
}

impl<E, const N: usize> AsMut<[E]> for SquareArray<E, N> {
    #[inline(always)]
    fn as_mut(&mut self) -> &mut [E] {
        self.0.as_flattened_mut()
    }
}

/// Stack arrays of exactly `N` elements.
#[derive(Clone, Copy, Debug, Default)]
pub struct Fixed<const N: usize>;

impl<const N: usize> Storage for Fixed<N> {
    type Array<E: Copy> = [E; N];
    #[inline(always)]
    fn filled<E: Copy>(n: usize, value: E) -> [E; N] {
        assert_eq!(n, N, "model has {n} joints, storage was sized for {N}");
        [value; N]
    }
    type Square<E: Copy> = SquareArray<E, N>;
    #[inline(always)]
    fn square<E: Copy>(n: usize, value: E) -> SquareArray<E, N> {
        assert_eq!(n, N, "model has {n} joints, storage was sized for {N}");
        SquareArray([[value; N]; N])
    }
}

/// Heap arrays sized at run time.
#[derive(Clone, Copy, Debug, Default)]
pub struct Dynamic;

impl Storage for Dynamic {
    type Array<E: Copy> = Vec<E>;
    fn filled<E: Copy>(n: usize, value: E) -> Vec<E> {
        alloc::vec![value; n]
    }
    type Square<E: Copy> = Vec<E>;
    fn square<E: Copy>(n: usize, value: E) -> Vec<E> {
        alloc::vec![value; n * n]
    }
}

/// Stack arrays of at most `CAP` elements (matrices of at most `CAP × CAP`): the storage of
/// models whose sizes differ by a constant stable Rust cannot name in a type, as a floating
/// base's `n = NV − 6` joints next to its `NV` velocities
/// ([`GenericFloatingModel`](crate::GenericFloatingModel) uses `Bounded<NV>`). No allocation.
#[derive(Clone, Copy, Debug, Default)]
pub struct Bounded<const CAP: usize>;

/// The first `len` of `CAP` values on the stack (the [`Storage::Array`] of [`Bounded<CAP>`]).
#[derive(Clone, Copy, Debug)]
pub struct BoundedArray<E, const CAP: usize> {
    data: [E; CAP],
    len: usize,
}

impl<E, const CAP: usize> AsRef<[E]> for BoundedArray<E, CAP> {
    #[inline(always)]
    fn as_ref(&self) -> &[E] {
        &self.data[..self.len]
    }
}

impl<E, const CAP: usize> AsMut<[E]> for BoundedArray<E, CAP> {
    #[inline(always)]
    fn as_mut(&mut self) -> &mut [E] {
        &mut self.data[..self.len]
    }
}

impl<E, const CAP: usize> core::ops::Index<usize> for BoundedArray<E, CAP> {
    type Output = E;
    #[inline(always)]
    fn index(&self, i: usize) -> &E {
        &self.as_ref()[i]
    }
}

impl<E, const CAP: usize> IndexMut<usize> for BoundedArray<E, CAP> {
    #[inline(always)]
    fn index_mut(&mut self, i: usize) -> &mut E {
        &mut self.as_mut()[i]
    }
}

/// An `n × n` matrix in the first `n²` entries of `CAP × CAP` on the stack, column-major (the
/// [`Storage::Square`] of [`Bounded<CAP>`]).
#[derive(Clone, Copy, Debug)]
pub struct BoundedSquare<E, const CAP: usize> {
    data: [[E; CAP]; CAP],
    len: usize,
}

impl<E, const CAP: usize> AsRef<[E]> for BoundedSquare<E, CAP> {
    #[inline(always)]
    fn as_ref(&self) -> &[E] {
        &self.data.as_flattened()[..self.len]
    }
}

impl<E, const CAP: usize> AsMut<[E]> for BoundedSquare<E, CAP> {
    #[inline(always)]
    fn as_mut(&mut self) -> &mut [E] {
        &mut self.data.as_flattened_mut()[..self.len]
    }
}

impl<const CAP: usize> Storage for Bounded<CAP> {
    type Array<E: Copy> = BoundedArray<E, CAP>;
    #[inline(always)]
    fn filled<E: Copy>(n: usize, value: E) -> BoundedArray<E, CAP> {
        assert!(
            n <= CAP,
            "model needs {n} entries, storage was sized for {CAP}"
        );
        BoundedArray {
            data: [value; CAP],
            len: n,
        }
    }
    type Square<E: Copy> = BoundedSquare<E, CAP>;
    #[inline(always)]
    fn square<E: Copy>(n: usize, value: E) -> BoundedSquare<E, CAP> {
        assert!(
            n <= CAP,
            "model needs {n}×{n} entries, storage was sized for {CAP}"
        );
        BoundedSquare {
            data: [[value; CAP]; CAP],
            len: n * n,
        }
    }
}
